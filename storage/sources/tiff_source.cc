#include "storage/sources/tiff_source.h"

#include <tiffio.h>

#include <algorithm>
#include <cstring>
#include <optional>
#include <vector>

#include "storage/sources/stream_volume_source.h"

namespace voxstore {
namespace {

// libtiff's client I/O over a ReadableFile; the last library message is kept for our errors.
struct ClientFile {
  std::unique_ptr<ReadableFile> file;
  uint64_t position = 0;
  std::string last_error;
};

tmsize_t ClientRead(thandle_t handle, void* buf, tmsize_t n) {
  auto* c = static_cast<ClientFile*>(handle);
  Result<size_t> got = c->file->ReadAt(c->position, buf, static_cast<size_t>(n));
  if (!got.ok()) {
    c->last_error = got.status().message();
    return -1;
  }
  c->position += *got;
  return static_cast<tmsize_t>(*got);
}

tmsize_t ClientWrite(thandle_t, void*, tmsize_t) { return -1; }

toff_t ClientSeek(thandle_t handle, toff_t offset, int whence) {
  auto* c = static_cast<ClientFile*>(handle);
  const uint64_t base = whence == SEEK_CUR ? c->position : whence == SEEK_END ? c->file->Size() : 0;
  c->position = base + offset;
  return c->position;
}

int ClientClose(thandle_t) { return 0; }
toff_t ClientSize(thandle_t handle) { return static_cast<ClientFile*>(handle)->file->Size(); }
int ClientMap(thandle_t, void**, toff_t*) { return 0; }
void ClientUnmap(thandle_t, void*, toff_t) {}

int KeepError(TIFF*, void* user_data, const char* module, const char* fmt, va_list ap) {
  char text[512];
  vsnprintf(text, sizeof text, fmt, ap);
  static_cast<ClientFile*>(user_data)->last_error = std::string(module ? module : "libtiff") + ": " + text;
  return 1;
}

int DropWarning(TIFF*, void*, const char*, const char*, va_list) { return 1; }

struct TiffClose {
  void operator()(TIFF* tif) const { TIFFClose(tif); }
};

// The page's sample type, or a description of what it holds instead.
Result<ScalarType> PageType(TIFF* tif, const std::string& where) {
  uint16_t spp = 1, bits = 1, format = SAMPLEFORMAT_UINT;
  TIFFGetFieldDefaulted(tif, TIFFTAG_SAMPLESPERPIXEL, &spp);
  TIFFGetFieldDefaulted(tif, TIFFTAG_BITSPERSAMPLE, &bits);
  TIFFGetFieldDefaulted(tif, TIFFTAG_SAMPLEFORMAT, &format);
  if (spp != 1) {
    return Status::Unsupported(where + ": " + std::to_string(spp) +
                               " samples per pixel are not supported (one grey channel)");
  }
  if (bits == 8 && format == SAMPLEFORMAT_UINT) return ScalarType::kUint8;
  if (bits == 16 && format == SAMPLEFORMAT_UINT) return ScalarType::kUint16;
  if (bits == 16 && format == SAMPLEFORMAT_INT) return ScalarType::kInt16;
  if (bits == 32 && format == SAMPLEFORMAT_IEEEFP) return ScalarType::kFloat32;
  const char* kind = format == SAMPLEFORMAT_IEEEFP ? "float"
                     : format == SAMPLEFORMAT_INT  ? "signed"
                                                   : "unsigned";
  return Status::Unsupported(where + ": " + std::to_string(bits) + "-bit " + kind +
                             " samples are not supported (8-bit unsigned, 16-bit, 32-bit float)");
}

class TiffSource final : public VolumeSource {
 public:
  TiffSource(std::unique_ptr<ClientFile> client, std::unique_ptr<TIFF, TiffClose> tif,
             std::vector<uint64_t> pages, const VolumeInfo& info, std::string path)
      : client_(std::move(client)),
        tif_(std::move(tif)),
        pages_(std::move(pages)),
        info_(info),
        path_(std::move(path)) {}

  const VolumeInfo& info() const override { return info_; }

  Status ReadSlices(int64_t z_begin, int64_t z_count, void* out) override {
    VOXSTORE_RETURN_IF_ERROR(CheckSliceRange(info_, z_begin, z_count));
    for (int64_t z = z_begin; z < z_begin + z_count; ++z) {
      char* slice = static_cast<char*>(out) + (z - z_begin) * info_.SliceBytes();
      VOXSTORE_RETURN_IF_ERROR(ReadPage(z, slice));
    }
    return Status::Ok();
  }

  std::string Describe() const override { return "tiff " + path_; }

 private:
  Status Fail(int64_t z, const std::string& what) {
    std::string message = path_ + ": page " + std::to_string(z) + ": " + what;
    if (!client_->last_error.empty()) message += " (" + client_->last_error + ")";
    client_->last_error.clear();
    return Status::Corruption(message);
  }

  Status ReadPage(int64_t z, char* slice) {
    TIFF* tif = tif_.get();
    if (!TIFFSetSubDirectory(tif, pages_[static_cast<size_t>(z)]))
      return Fail(z, "cannot read the directory");
    const size_t elem = ScalarSize(info_.type);
    const size_t row_bytes = static_cast<size_t>(info_.dims.x) * elem;
    const uint32_t height = static_cast<uint32_t>(info_.dims.y), width = static_cast<uint32_t>(info_.dims.x);
    if (!TIFFIsTiled(tif)) {
      uint32_t rows_per_strip = height;
      TIFFGetFieldDefaulted(tif, TIFFTAG_ROWSPERSTRIP, &rows_per_strip);
      rows_per_strip = std::min(std::max<uint32_t>(rows_per_strip, 1), height);
      for (uint32_t row = 0; row < height; row += rows_per_strip) {
        const uint32_t rows = std::min(rows_per_strip, height - row);
        const tmsize_t want = static_cast<tmsize_t>(rows * row_bytes);
        const tmsize_t got =
            TIFFReadEncodedStrip(tif, TIFFComputeStrip(tif, row, 0), slice + row * row_bytes, want);
        if (got != want) return Fail(z, "strip at row " + std::to_string(row) + " is truncated or corrupt");
      }
      return Status::Ok();
    }
    uint32_t tile_w = 0, tile_h = 0;
    TIFFGetField(tif, TIFFTAG_TILEWIDTH, &tile_w);
    TIFFGetField(tif, TIFFTAG_TILELENGTH, &tile_h);
    if (tile_w == 0 || tile_h == 0) return Fail(z, "tiles of size 0");
    tile_.resize(static_cast<size_t>(TIFFTileSize(tif)));
    for (uint32_t ty = 0; ty < height; ty += tile_h) {
      for (uint32_t tx = 0; tx < width; tx += tile_w) {
        const tmsize_t got = TIFFReadEncodedTile(tif, TIFFComputeTile(tif, tx, ty, 0, 0), tile_.data(),
                                                 static_cast<tmsize_t>(tile_.size()));
        if (got < static_cast<tmsize_t>(static_cast<size_t>(tile_w) * tile_h * elem))
          return Fail(
              z, "tile at (" + std::to_string(tx) + ", " + std::to_string(ty) + ") is truncated or corrupt");
        const uint32_t w = std::min(tile_w, width - tx), h = std::min(tile_h, height - ty);
        for (uint32_t r = 0; r < h; ++r) {
          std::memcpy(slice + (ty + r) * row_bytes + tx * elem, tile_.data() + r * tile_w * elem, w * elem);
        }
      }
    }
    return Status::Ok();
  }

  std::unique_ptr<ClientFile> client_;
  std::unique_ptr<TIFF, TiffClose> tif_;
  std::vector<uint64_t> pages_;  // directory offset of each page (z)
  VolumeInfo info_;
  std::string path_;
  std::vector<char> tile_;
};

}  // namespace

Result<std::unique_ptr<VolumeSource>> OpenTiffSource(FileSystem* fs, const std::string& path) {
  auto client = std::make_unique<ClientFile>();
  VOXSTORE_ASSIGN_OR_RETURN(client->file, fs->NewReadableFile(path));
  TIFFOpenOptions* options = TIFFOpenOptionsAlloc();
  TIFFOpenOptionsSetErrorHandlerExtR(options, KeepError, client.get());
  TIFFOpenOptionsSetWarningHandlerExtR(options, DropWarning, client.get());
  std::unique_ptr<TIFF, TiffClose> tif(TIFFClientOpenExt(path.c_str(), "rm", client.get(), ClientRead,
                                                         ClientWrite, ClientSeek, ClientClose, ClientSize,
                                                         ClientMap, ClientUnmap, options));
  TIFFOpenOptionsFree(options);
  if (!tif) {
    return Status::Corruption(path + ": expected a TIFF or BigTIFF file" +
                              (client->last_error.empty() ? "" : " (" + client->last_error + ")"));
  }
  VolumeInfo info;
  std::vector<uint64_t> pages;
  do {
    const std::string where = path + ": page " + std::to_string(pages.size());
    uint32_t width = 0, height = 0;
    TIFFGetField(tif.get(), TIFFTAG_IMAGEWIDTH, &width);
    TIFFGetField(tif.get(), TIFFTAG_IMAGELENGTH, &height);
    VOXSTORE_ASSIGN_OR_RETURN(ScalarType type, PageType(tif.get(), where));
    if (pages.empty()) {
      info.dims.x = width, info.dims.y = height, info.type = type;
    } else if (width != info.dims.x || height != info.dims.y || type != info.type) {
      return Status::Corruption(where + ": " + std::to_string(width) + "x" + std::to_string(height) + " " +
                                std::string(ScalarTypeName(type)) + ", expected " +
                                std::to_string(info.dims.x) + "x" + std::to_string(info.dims.y) + " " +
                                std::string(ScalarTypeName(info.type)) + " like page 0");
    }
    pages.push_back(TIFFCurrentDirOffset(tif.get()));
  } while (TIFFReadDirectory(tif.get()));
  if (!client->last_error.empty()) {
    return Status::Corruption(path + ": page " + std::to_string(pages.size()) +
                              ": cannot read the directory (" + client->last_error + ")");
  }
  info.dims.z = static_cast<int64_t>(pages.size());
  VOXSTORE_RETURN_IF_ERROR(ValidateDims(info.dims, path + ": pages of width x height, page count"));
  return std::unique_ptr<VolumeSource>(
      new TiffSource(std::move(client), std::move(tif), std::move(pages), info, path));
}

}  // namespace voxstore
