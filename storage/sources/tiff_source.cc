#include "storage/sources/tiff_source.h"

#include <tiffio.h>

#include <algorithm>
#include <cstring>
#include <optional>
#include <vector>

#include "storage/sources/slice_stack_source.h"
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

// One TIFF file opened through FileSystem.
struct OpenedTiff {
  std::unique_ptr<ClientFile> client;
  std::unique_ptr<TIFF, TiffClose> tif;
};

Result<OpenedTiff> OpenTiffFile(FileSystem* fs, const std::string& path) {
  OpenedTiff out;
  out.client = std::make_unique<ClientFile>();
  VOXSTORE_ASSIGN_OR_RETURN(out.client->file, fs->NewReadableFile(path));
  TIFFOpenOptions* options = TIFFOpenOptionsAlloc();
  TIFFOpenOptionsSetErrorHandlerExtR(options, KeepError, out.client.get());
  TIFFOpenOptionsSetWarningHandlerExtR(options, DropWarning, out.client.get());
  out.tif.reset(TIFFClientOpenExt(path.c_str(), "rm", out.client.get(), ClientRead, ClientWrite, ClientSeek,
                                  ClientClose, ClientSize, ClientMap, ClientUnmap, options));
  TIFFOpenOptionsFree(options);
  if (!out.tif) {
    return Status::Corruption(path + ": expected a TIFF or BigTIFF file" +
                              (out.client->last_error.empty() ? "" : " (" + out.client->last_error + ")"));
  }
  return out;
}

// Where slice z is: a page (image file directory) of one of the files.
struct Page {
  size_t file = 0;
  uint64_t offset = 0;  // of its directory
  int64_t number = 0;   // the page's index inside its file, for errors
};

// The pages of `path`, appended to *pages (file index `file`); every page must match *info, which
// the first page of all fills (info->dims.z stays as it is).
Status ScanPages(FileSystem* fs, const std::string& path, size_t file, VolumeInfo* info,
                 std::vector<Page>* pages) {
  VOXSTORE_ASSIGN_OR_RETURN(OpenedTiff opened, OpenTiffFile(fs, path));
  TIFF* tif = opened.tif.get();
  int64_t number = 0;
  do {
    const std::string where = path + ": page " + std::to_string(number);
    uint32_t width = 0, height = 0;
    TIFFGetField(tif, TIFFTAG_IMAGEWIDTH, &width);
    TIFFGetField(tif, TIFFTAG_IMAGELENGTH, &height);
    VOXSTORE_ASSIGN_OR_RETURN(ScalarType type, PageType(tif, where));
    if (pages->empty()) {
      info->dims.x = width, info->dims.y = height, info->type = type;
    } else if (width != info->dims.x || height != info->dims.y || type != info->type) {
      return Status::Corruption(where + ": " + std::to_string(width) + "x" + std::to_string(height) + " " +
                                std::string(ScalarTypeName(type)) + ", expected " +
                                std::to_string(info->dims.x) + "x" + std::to_string(info->dims.y) + " " +
                                std::string(ScalarTypeName(info->type)) + " like page 0" +
                                (file == 0 ? "" : " of the first file"));
    }
    pages->push_back(Page{file, TIFFCurrentDirOffset(tif), number++});
  } while (TIFFReadDirectory(tif));
  if (!opened.client->last_error.empty()) {
    return Status::Corruption(path + ": page " + std::to_string(number) + ": cannot read the directory (" +
                              opened.client->last_error + ")");
  }
  return Status::Ok();
}

class TiffSource final : public VolumeSource {
 public:
  TiffSource(FileSystem* fs, std::vector<std::string> paths, std::vector<Page> pages, const VolumeInfo& info,
             std::string description)
      : fs_(fs),
        paths_(std::move(paths)),
        pages_(std::move(pages)),
        info_(info),
        description_(std::move(description)) {}

  const VolumeInfo& info() const override { return info_; }

  Status ReadSlices(int64_t z_begin, int64_t z_count, void* out) override {
    VOXSTORE_RETURN_IF_ERROR(CheckSliceRange(info_, z_begin, z_count));
    for (int64_t z = z_begin; z < z_begin + z_count; ++z) {
      char* slice = static_cast<char*>(out) + (z - z_begin) * info_.SliceBytes();
      VOXSTORE_RETURN_IF_ERROR(ReadPage(pages_[static_cast<size_t>(z)], slice));
    }
    return Status::Ok();
  }

  std::string Describe() const override { return description_; }

 private:
  Status Fail(const Page& page, const std::string& what) {
    std::string message = paths_[page.file] + ": page " + std::to_string(page.number) + ": " + what;
    if (!open_.client->last_error.empty()) message += " (" + open_.client->last_error + ")";
    open_.client->last_error.clear();
    return Status::Corruption(message);
  }

  Status ReadPage(const Page& page, char* slice) {
    if (!open_.tif || open_file_ != page.file) {  // a stack of files keeps one open at a time
      open_ = {};
      VOXSTORE_ASSIGN_OR_RETURN(open_, OpenTiffFile(fs_, paths_[page.file]));
      open_file_ = page.file;
    }
    TIFF* tif = open_.tif.get();
    if (!TIFFSetSubDirectory(tif, page.offset)) return Fail(page, "cannot read the directory");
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
        if (got != want)
          return Fail(page, "strip at row " + std::to_string(row) + " is truncated or corrupt");
      }
      return Status::Ok();
    }
    uint32_t tile_w = 0, tile_h = 0;
    TIFFGetField(tif, TIFFTAG_TILEWIDTH, &tile_w);
    TIFFGetField(tif, TIFFTAG_TILELENGTH, &tile_h);
    if (tile_w == 0 || tile_h == 0) return Fail(page, "tiles of size 0");
    // Tiles are multiples of 16 (TIFF 6.0); one larger than the page rounded up to that holds only
    // padding, and its size is the header's word: refused rather than allocated.
    const auto round16 = [](uint32_t v) { return (static_cast<uint64_t>(v) + 15) / 16 * 16; };
    if (tile_w > round16(width) || tile_h > round16(height)) {
      return Fail(page, "tiles of " + std::to_string(tile_w) + "x" + std::to_string(tile_h) +
                            " are larger than the " + std::to_string(width) + "x" + std::to_string(height) +
                            " page");
    }
    const tmsize_t tile_bytes = TIFFTileSize(tif);
    if (tile_bytes <= 0) return Fail(page, "cannot size its tiles");
    tile_.resize(static_cast<size_t>(tile_bytes));
    for (uint32_t ty = 0; ty < height; ty += tile_h) {
      for (uint32_t tx = 0; tx < width; tx += tile_w) {
        const tmsize_t got = TIFFReadEncodedTile(tif, TIFFComputeTile(tif, tx, ty, 0, 0), tile_.data(),
                                                 static_cast<tmsize_t>(tile_.size()));
        if (got < static_cast<tmsize_t>(static_cast<size_t>(tile_w) * tile_h * elem))
          return Fail(page, "tile at (" + std::to_string(tx) + ", " + std::to_string(ty) +
                                ") is truncated or corrupt");
        const uint32_t w = std::min(tile_w, width - tx), h = std::min(tile_h, height - ty);
        for (uint32_t r = 0; r < h; ++r) {
          std::memcpy(slice + (ty + r) * row_bytes + tx * elem, tile_.data() + r * tile_w * elem, w * elem);
        }
      }
    }
    return Status::Ok();
  }

  FileSystem* fs_;
  std::vector<std::string> paths_;
  std::vector<Page> pages_;  // slice z's page
  VolumeInfo info_;
  std::string description_;
  OpenedTiff open_;  // the file of the last page read
  size_t open_file_ = 0;
  std::vector<char> tile_;
};

Result<std::unique_ptr<VolumeSource>> OpenTiffPages(FileSystem* fs, std::vector<std::string> paths,
                                                    const std::string& where, std::string description) {
  VolumeInfo info;
  std::vector<Page> pages;
  for (size_t i = 0; i < paths.size(); ++i)
    VOXSTORE_RETURN_IF_ERROR(ScanPages(fs, paths[i], i, &info, &pages));
  info.dims.z = static_cast<int64_t>(pages.size());
  VOXSTORE_RETURN_IF_ERROR(ValidateDims(info.dims, where));
  return std::unique_ptr<VolumeSource>(
      new TiffSource(fs, std::move(paths), std::move(pages), info, std::move(description)));
}

}  // namespace

Result<std::unique_ptr<VolumeSource>> OpenTiffSource(FileSystem* fs, const std::string& path) {
  return OpenTiffPages(fs, {path}, path + ": pages of width x height, page count", "tiff " + path);
}

Result<std::unique_ptr<VolumeSource>> OpenTiffSliceSource(FileSystem* fs, const std::string& dir,
                                                          const std::string& pattern) {
  VOXSTORE_ASSIGN_OR_RETURN(std::vector<std::string> paths, FindSliceFiles(fs, dir, pattern));
  const std::string description =
      "tiff slices " + JoinPath(dir, pattern) + " (" + std::to_string(paths.size()) + " files)";
  return OpenTiffPages(fs, std::move(paths), JoinPath(dir, pattern) + ": pages of width x height, page count",
                       description);
}

}  // namespace voxstore
