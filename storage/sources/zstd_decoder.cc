// Streaming zstd decoding over a ReadableFile, one compressed chunk at a time.
#include <zstd.h>

#include <vector>

#include "storage/sources/decoder.h"

namespace voxstore {
namespace {

class ZstdDecoder final : public Decoder {
 public:
  ZstdDecoder(const ReadableFile* file, uint64_t offset)
      : file_(file), start_(offset), chunk_(ZSTD_DStreamInSize()), dctx_(ZSTD_createDCtx()) {
    Rewind();
  }

  Result<size_t> Read(void* buf, size_t n) override {
    if (dctx_ == nullptr) return Status::IOError(file_->path() + ": cannot allocate a zstd decoder");
    ZSTD_outBuffer out{buf, n, 0};
    while (out.pos < out.size) {
      if (in_.pos == in_.size && !eof_) {
        VOXSTORE_ASSIGN_OR_RETURN(size_t got, file_->ReadAt(file_pos_, chunk_.data(), chunk_.size()));
        file_pos_ += got;
        eof_ = got == 0;
        in_ = ZSTD_inBuffer{chunk_.data(), got, 0};
      }
      const size_t before = out.pos;
      const size_t ret = ZSTD_decompressStream(dctx_.get(), &out, &in_);
      if (ZSTD_isError(ret)) {
        return Status::Corruption(file_->path() + ": zstd data is corrupt (" + ZSTD_getErrorName(ret) + ")");
      }
      if (eof_ && in_.pos == in_.size && out.pos == before) break;  // input used up, nothing buffered
    }
    return out.pos;
  }

  Status Restart() override {
    Rewind();
    return Status::Ok();
  }

 private:
  struct FreeDCtx {
    void operator()(ZSTD_DCtx* d) const { ZSTD_freeDCtx(d); }
  };

  void Rewind() {
    if (dctx_ != nullptr) ZSTD_DCtx_reset(dctx_.get(), ZSTD_reset_session_only);
    file_pos_ = start_;
    eof_ = false;
    in_ = ZSTD_inBuffer{chunk_.data(), 0, 0};
  }

  const ReadableFile* file_;
  uint64_t start_;
  uint64_t file_pos_ = 0;
  bool eof_ = false;
  std::vector<char> chunk_;
  ZSTD_inBuffer in_{};
  std::unique_ptr<ZSTD_DCtx, FreeDCtx> dctx_;
};

}  // namespace

std::unique_ptr<Decoder> NewZstdDecoder(const ReadableFile* file, uint64_t offset) {
  return std::make_unique<ZstdDecoder>(file, offset);
}

}  // namespace voxstore
