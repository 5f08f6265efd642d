// WriteImage: an Image into a PNG or OpenEXR file, chosen by the path's extension.
#include "render/image.h"

namespace voxstore {
namespace {

bool EndsWith(const std::string& path, const std::string& ext) {
  return path.size() >= ext.size() && path.compare(path.size() - ext.size(), ext.size(), ext) == 0;
}

}  // namespace

Status CheckImagePath(const std::string& path) {
  if (EndsWith(path, ".png") || EndsWith(path, ".exr")) return Status::Ok();
  return Status::InvalidArgument(path + ": output must end in .png or .exr");
}

Status WriteImage(FileSystem* fs, const std::string& path, const Image& image) {
  VOXSTORE_RETURN_IF_ERROR(CheckImagePath(path));
  if (!EndsWith(path, ".png")) return render::WriteExr(fs, path, image, render::ExrPixelType::kHalf);
  Result<std::string> png = EncodePng(image);
  if (!png.ok()) return Status::IOError(path + ": " + png.status().message());
  return WriteFileAtomically(fs, path, *png);
}

}  // namespace voxstore
