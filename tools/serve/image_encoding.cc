#include "tools/serve/image_encoding.h"

#include <memory>

#if VOXSTORE_HAVE_TURBOJPEG
#include <turbojpeg.h>
#endif

namespace voxstore::tools::serve {

namespace {

Result<std::string> EncodeJpeg(const Image& image, int quality) {
#if VOXSTORE_HAVE_TURBOJPEG
  std::vector<uint8_t> rgba = ImageToRgba8(image);
  // TJPF_RGBX drops alpha; background pixels are (0, 0, 0, 0), so they come out black.
  std::unique_ptr<void, int (*)(tjhandle)> handle(tjInitCompress(), tjDestroy);
  if (!handle) return Status::IOError("jpeg: cannot start the encoder");
  unsigned char* out = nullptr;
  unsigned long size = 0;
  if (tjCompress2(handle.get(), rgba.data(), image.width, 0, image.height, TJPF_RGBX, &out, &size, TJSAMP_420,
                  quality, TJFLAG_FASTDCT) != 0) {
    tjFree(out);
    return Status::IOError(std::string("jpeg: ") + tjGetErrorStr2(handle.get()));
  }
  std::string bytes(reinterpret_cast<const char*>(out), size);
  tjFree(out);
  return bytes;
#else
  (void)image;
  (void)quality;
  return Status::Unsupported("format jpeg: this voxstore was built without libjpeg-turbo (libturbojpeg0-dev)");
#endif
}

Result<std::string> EncodeExr(const Image& image) {
  // The library writes OpenEXR only to files: a file of an in-memory file system.
  std::unique_ptr<FileSystem> memory = NewMemoryFileSystem();
  VOXSTORE_RETURN_IF_ERROR(WriteImage(memory.get(), "frame.exr", image));
  return ReadFileToString(memory.get(), "frame.exr");
}

}  // namespace

bool HaveJpeg() { return VOXSTORE_HAVE_TURBOJPEG != 0; }

Result<EncodedImage> EncodeImage(const Image& image, std::string_view format, int quality) {
  if (format == "auto") {
    format = HaveJpeg() && static_cast<int64_t>(image.width) * image.height > kAutoJpegPixels ? "jpeg" : "png";
  }
  if (format == "png") {
    VOXSTORE_ASSIGN_OR_RETURN(std::string bytes, EncodePng(image));
    return EncodedImage{std::move(bytes), "image/png"};
  }
  if (format == "jpeg") {
    VOXSTORE_ASSIGN_OR_RETURN(std::string bytes, EncodeJpeg(image, quality));
    return EncodedImage{std::move(bytes), "image/jpeg"};
  }
  if (format == "exr") {
    VOXSTORE_ASSIGN_OR_RETURN(std::string bytes, EncodeExr(image));
    return EncodedImage{std::move(bytes), "image/x-exr"};
  }
  return Status::InvalidArgument("format '" + std::string(format) + "': expected auto, png, jpeg or exr");
}

}  // namespace voxstore::tools::serve
