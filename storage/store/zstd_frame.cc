#include "storage/store/zstd_frame.h"

#include <zstd.h>

namespace voxstore {

Result<std::string> CompressZstdFrame(std::string_view raw, int level) {
  std::string out(ZSTD_compressBound(raw.size()), '\0');
  const size_t n = ZSTD_compress(out.data(), out.size(), raw.data(), raw.size(), level);
  if (ZSTD_isError(n)) return Status::IOError(std::string("zstd compression failed: ") + ZSTD_getErrorName(n));
  out.resize(n);
  return out;
}

Result<std::string> DecompressZstdFrame(std::string_view stored, size_t raw_bytes, const std::string& what) {
  std::string out(raw_bytes, '\0');
  const size_t n = ZSTD_decompress(out.data(), out.size(), stored.data(), stored.size());
  if (ZSTD_isError(n) || n != raw_bytes) {
    return Status::Corruption(what + ": does not decompress to its " + std::to_string(raw_bytes) + " bytes");
  }
  return out;
}

}  // namespace voxstore
