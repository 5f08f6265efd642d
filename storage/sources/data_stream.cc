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

// Compressed data: decodes forward, skipping by decoding into a scratch buffer, restarting the
// decoder when a read starts behind the current position.
class DecodingDataStream final : public DataStream {
 public:
  DecodingDataStream(std::unique_ptr<ReadableFile> file, Codec codec, std::unique_ptr<Decoder> decoder)
      : file_(std::move(file)), codec_(codec), decoder_(std::move(decoder)) {}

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
      return Status::Corruption(path() + ": " + std::string(CodecName(codec_)) +
                                " data is longer than the expected " + std::to_string(offset) + " bytes");
    }
    return Status::Ok();
  }

  const std::string& path() const override { return file_->path(); }
  Codec codec() const override { return codec_; }

 private:
  static constexpr size_t kScratchBytes = 1 << 18;

  // Decodes the next bytes; after a failure the decoder's state is unknown, so the next seek restarts.
  Result<size_t> Decode(void* buf, size_t n) {
    Result<size_t> got = decoder_->Read(buf, n);
    if (!got.ok()) {
      failed_ = true;
      return got.status();
    }
    pos_ += *got;
    return *got;
  }

  Status SeekTo(uint64_t offset) {
    if (offset < pos_ || failed_) {
      VOXSTORE_RETURN_IF_ERROR(decoder_->Restart());
      pos_ = 0;
      failed_ = false;
    }
    if (pos_ < offset && scratch_.empty()) scratch_.resize(kScratchBytes);
    while (pos_ < offset) {
      const size_t want = static_cast<size_t>(std::min<uint64_t>(scratch_.size(), offset - pos_));
      VOXSTORE_ASSIGN_OR_RETURN(size_t got, Decode(scratch_.data(), want));
      if (got < want) return Truncated(offset);
    }
    return Status::Ok();
  }

  Status Truncated(uint64_t expected) const {
    return Status::Corruption(path() + ": " + std::string(CodecName(codec_)) + " data ends after " +
                              std::to_string(pos_) + " bytes, expected at least " + std::to_string(expected));
  }

  std::unique_ptr<ReadableFile> file_;
  Codec codec_;
  std::unique_ptr<Decoder> decoder_;
  uint64_t pos_ = 0;  // decoded bytes consumed so far
  bool failed_ = false;
  std::vector<char> scratch_;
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

Result<std::unique_ptr<DataStream>> OpenDataStream(FileSystem* fs, const std::string& path,
                                                   uint64_t file_offset, Codec codec) {
  VOXSTORE_ASSIGN_OR_RETURN(std::unique_ptr<ReadableFile> file, fs->NewReadableFile(path));
  if (codec == Codec::kNone) {
    return std::unique_ptr<DataStream>(new PlainDataStream(std::move(file), file_offset));
  }
  std::unique_ptr<Decoder> decoder = codec == Codec::kZstd
                                         ? NewZstdDecoder(file.get(), file_offset)
                                         : NewInflateDecoder(file.get(), file_offset, codec);
  return std::unique_ptr<DataStream>(new DecodingDataStream(std::move(file), codec, std::move(decoder)));
}

}  // namespace voxstore
