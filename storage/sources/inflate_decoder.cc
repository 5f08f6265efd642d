// gzip and zlib decoding with Boost.iostreams over a source device that wraps a ReadableFile.
// Boost reports failures by exceptions; they are caught here and become a Status.
#include <boost/iostreams/categories.hpp>
#include <boost/iostreams/filter/gzip.hpp>
#include <boost/iostreams/filter/zlib.hpp>
#include <boost/iostreams/filtering_streambuf.hpp>
#include <exception>
#include <ios>
#include <string>

#include "storage/sources/decoder.h"

namespace voxstore {
namespace {

namespace bio = boost::iostreams;

constexpr std::streamsize kBufferBytes = 1 << 16;

// Where a FileDevice reads next and the error that made it throw; shared because Boost copies devices.
struct DeviceState {
  uint64_t pos = 0;
  Status error;
};

// A Boost.iostreams Source reading a ReadableFile from DeviceState::pos on.
class FileDevice {
 public:
  using char_type = char;
  using category = bio::source_tag;

  FileDevice(const ReadableFile* file, DeviceState* state) : file_(file), state_(state) {}

  std::streamsize read(char* s, std::streamsize n) {
    Result<size_t> got = file_->ReadAt(state_->pos, s, static_cast<size_t>(n));
    if (!got.ok()) {
      state_->error = got.status();
      throw std::ios_base::failure(got.status().message());
    }
    if (*got == 0) return -1;
    state_->pos += *got;
    return static_cast<std::streamsize>(*got);
  }

 private:
  const ReadableFile* file_;
  DeviceState* state_;
};

// What went wrong, in words, from zlib's return codes.
std::string ZlibReason(int code) {
  if (code == bio::zlib::data_error) return "invalid deflate data";
  if (code == bio::zlib::buf_error) return "truncated deflate data";
  if (code == bio::zlib::mem_error) return "out of memory";
  return "zlib error " + std::to_string(code);
}

std::string GzipReason(const bio::gzip_error& e) {
  switch (e.error()) {
    case bio::gzip::zlib_error:
      return ZlibReason(e.zlib_error_code());
    case bio::gzip::bad_crc:
      return "CRC mismatch";
    case bio::gzip::bad_length:
      return "length mismatch";
    case bio::gzip::bad_header:
      return "bad gzip header";
    case bio::gzip::bad_footer:
      return "missing or bad gzip footer";
    case bio::gzip::bad_method:
      return "unsupported compression method";
  }
  return e.what();
}

class InflateDecoder final : public Decoder {
 public:
  InflateDecoder(const ReadableFile* file, uint64_t offset, Codec codec)
      : file_(file), start_(offset), codec_(codec) {}

  Result<size_t> Read(void* buf, size_t n) override {
    if (chain_ == nullptr) VOXSTORE_RETURN_IF_ERROR(Restart());
    auto* out = static_cast<char*>(buf);
    size_t total = 0;
    try {
      while (total < n) {
        const std::streamsize got = chain_->sgetn(out + total, static_cast<std::streamsize>(n - total));
        if (got <= 0) break;
        total += static_cast<size_t>(got);
      }
    } catch (const bio::gzip_error& e) {
      return Failed(GzipReason(e));
    } catch (const bio::zlib_error& e) {
      return Failed(ZlibReason(e.error()));
    } catch (const std::exception& e) {
      return Failed(e.what());
    }
    return total;
  }

  // The filter chain is unusable after an exception; the caller restarts before reading again.
  Status Failed(const std::string& reason) {
    chain_.reset();
    if (!state_.error.ok()) return state_.error;  // the file read failed, not the decoding
    return Status::Corruption(file_->path() + ": " + std::string(CodecName(codec_)) +
                              " data is corrupt or truncated (" + reason + ")");
  }

  Status Restart() override {
    state_ = DeviceState{start_, Status::Ok()};
    try {
      chain_ = std::make_unique<bio::filtering_streambuf<bio::input>>();
      if (codec_ == Codec::kGzip) {
        chain_->push(bio::gzip_decompressor(bio::gzip::default_window_bits, kBufferBytes));
      } else {
        chain_->push(bio::zlib_decompressor(bio::zlib_params(), kBufferBytes));
      }
      chain_->push(FileDevice(file_, &state_), kBufferBytes);
    } catch (const std::exception& e) {
      chain_.reset();
      return Status::IOError(file_->path() + ": cannot start " + std::string(CodecName(codec_)) +
                             " decoding (" + e.what() + ")");
    }
    return Status::Ok();
  }

 private:
  const ReadableFile* file_;
  uint64_t start_;
  Codec codec_;
  DeviceState state_;
  std::unique_ptr<bio::filtering_streambuf<bio::input>> chain_;
};

}  // namespace

std::unique_ptr<Decoder> NewInflateDecoder(const ReadableFile* file, uint64_t offset, Codec codec) {
  return std::make_unique<InflateDecoder>(file, offset, codec);
}

}  // namespace voxstore
