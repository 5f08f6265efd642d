#include "storage/sources/data_stream.h"

#include <algorithm>
#include <vector>

#include "storage/sources/decoder.h"

namespace voxstore {
namespace {

// Uncompressed data: every read goes straight to the file.
class PlainDataStream final : public DataStream {
 public:
  PlainDataStream(std::unique_ptr<ReadableFile> file, uint64_t file_offset)
      : file_(std::move(file)), file_offset_(file_offset) {}

  Status ReadAt(uint64_t offset, void* buf, size_t n) override {
    const uint64_t at = file_offset_ + offset;
    VOXSTORE_ASSIGN_OR_RETURN(size_t got, file_->ReadAt(at, buf, n));
    if (got < n) {
      return Status::Corruption(path() + ": data ends at byte " + std::to_string(at + got) +
                                ", expected at least " + std::to_string(at + n));
    }
    return Status::Ok();
  }

  Status ExpectEndAt(uint64_t offset) override {
    const uint64_t expected = file_offset_ + offset;
    if (file_->Size() != expected) {
      return Status::Corruption(path() + ": size " + std::to_string(file_->Size()) + " bytes, expected " +
                                std::to_string(expected));
    }
    return Status::Ok();
  }

  const std::string& path() const override { return file_->path(); }
  Codec codec() const override { return Codec::kNone; }

 private:
  std::unique_ptr<ReadableFile> file_;
  uint64_t file_offset_;
};

// A compressed stream's decoding state: what a KeepDecoderScope keeps when the stream closes.
struct DecoderState {
  FileSystem* fs;
  std::string path;  // as opened
  uint64_t file_offset;
  Codec codec;
  std::unique_ptr<ReadableFile> file;
  std::unique_ptr<Decoder> decoder;  // reads `file`
  uint64_t pos = 0;                  // decoded bytes consumed so far
  bool failed = false;
  std::vector<char> scratch;
};

bool SameData(const DecoderState& a, const DecoderState& b) {
  return a.fs == b.fs && a.path == b.path && a.file_offset == b.file_offset && a.codec == b.codec;
}

thread_local int open_keep_scopes = 0;
thread_local std::unique_ptr<DecoderState> kept_decoder;

// Compressed data: decodes forward, skipping by decoding into a scratch buffer, restarting the
// decoder when a read starts behind the current position.
class DecodingDataStream final : public DataStream {
 public:
  explicit DecodingDataStream(std::unique_ptr<DecoderState> state) : s_(std::move(state)) {}
  // Kept unless the kept decoder reads the same data and is further along (a short read of the
  // header must not replace the decoder a series will go on with).
  ~DecodingDataStream() override {
    if (open_keep_scopes == 0 || s_->failed) return;
    if (kept_decoder == nullptr || !SameData(*kept_decoder, *s_) || kept_decoder->pos <= s_->pos) {
      kept_decoder = std::move(s_);
    }
  }

  Status ReadAt(uint64_t offset, void* buf, size_t n) override {
    VOXSTORE_RETURN_IF_ERROR(SeekTo(offset));
    VOXSTORE_ASSIGN_OR_RETURN(size_t got, Decode(buf, n));
    if (got < n) return Truncated(offset + n);
    return Status::Ok();
  }

  Status ExpectEndAt(uint64_t offset) override {
    VOXSTORE_RETURN_IF_ERROR(SeekTo(offset));
    char extra;
    VOXSTORE_ASSIGN_OR_RETURN(size_t got, Decode(&extra, 1));
    if (got != 0) {
      return Status::Corruption(path() + ": " + std::string(CodecName(s_->codec)) +
                                " data is longer than the expected " + std::to_string(offset) + " bytes");
    }
    return Status::Ok();
  }

  const std::string& path() const override { return s_->file->path(); }
  Codec codec() const override { return s_->codec; }

 private:
  static constexpr size_t kScratchBytes = 1 << 18;

  // Decodes the next bytes; after a failure the decoder's state is unknown, so the next seek restarts.
  Result<size_t> Decode(void* buf, size_t n) {
    Result<size_t> got = s_->decoder->Read(buf, n);
    if (!got.ok()) {
      s_->failed = true;
      return got.status();
    }
    s_->pos += *got;
    return *got;
  }

  Status SeekTo(uint64_t offset) {
    // The kept decoder of the same data, where it gets to `offset` with less decoding than ours.
    if (kept_decoder != nullptr && SameData(*kept_decoder, *s_) && kept_decoder->pos <= offset &&
        (kept_decoder->pos > s_->pos || offset < s_->pos || s_->failed)) {
      s_ = std::move(kept_decoder);
    }
    if (offset < s_->pos || s_->failed) {
      VOXSTORE_RETURN_IF_ERROR(s_->decoder->Restart());
      s_->pos = 0;
      s_->failed = false;
    }
    std::vector<char>& scratch = s_->scratch;
    if (s_->pos < offset && scratch.empty()) scratch.resize(kScratchBytes);
    while (s_->pos < offset) {
      const size_t want = static_cast<size_t>(std::min<uint64_t>(scratch.size(), offset - s_->pos));
      VOXSTORE_ASSIGN_OR_RETURN(size_t got, Decode(scratch.data(), want));
      if (got < want) return Truncated(offset);
    }
    return Status::Ok();
  }

  Status Truncated(uint64_t expected) const {
    return Status::Corruption(path() + ": " + std::string(CodecName(s_->codec)) + " data ends after " +
                              std::to_string(s_->pos) + " bytes, expected at least " + std::to_string(expected));
  }

  std::unique_ptr<DecoderState> s_;
};

}  // namespace

std::string_view CodecName(Codec codec) {
  switch (codec) {
    case Codec::kNone:
      return "raw";
    case Codec::kGzip:
      return "gzip";
    case Codec::kZlib:
      return "zlib";
    case Codec::kZstd:
      return "zstd";
  }
  return "unknown";
}

KeepDecoderScope::KeepDecoderScope() { ++open_keep_scopes; }

KeepDecoderScope::~KeepDecoderScope() {
  if (--open_keep_scopes == 0) kept_decoder.reset();
}

Result<std::unique_ptr<DataStream>> OpenDataStream(FileSystem* fs, const std::string& path,
                                                   uint64_t file_offset, Codec codec) {
  VOXSTORE_ASSIGN_OR_RETURN(std::unique_ptr<ReadableFile> file, fs->NewReadableFile(path));
  if (codec == Codec::kNone) {
    return std::unique_ptr<DataStream>(new PlainDataStream(std::move(file), file_offset));
  }
  auto state = std::make_unique<DecoderState>(DecoderState{fs, path, file_offset, codec, std::move(file), nullptr});
  state->decoder = codec == Codec::kZstd ? NewZstdDecoder(state->file.get(), file_offset)
                                         : NewInflateDecoder(state->file.get(), file_offset, codec);
  return std::unique_ptr<DataStream>(new DecodingDataStream(std::move(state)));
}

}  // namespace voxstore
