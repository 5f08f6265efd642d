#include "tests/storage/sources/source_test_util.h"

#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <cstring>
#include <numeric>
#include <random>

namespace voxstore::testing {
namespace {

uint64_t Mix(uint64_t v) {  // splitmix64 finaliser
  v += 0x9e3779b97f4a7c15ull;
  v = (v ^ (v >> 30)) * 0xbf58476d1ce4e5b9ull;
  v = (v ^ (v >> 27)) * 0x94d049bb133111ebull;
  return v ^ (v >> 31);
}

std::string Deflate(const std::string& data, int window_bits) {
  z_stream z{};
  EXPECT_EQ(deflateInit2(&z, Z_BEST_SPEED, Z_DEFLATED, window_bits, 8, Z_DEFAULT_STRATEGY), Z_OK);
  std::string out(deflateBound(&z, data.size()) + 64, '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  z.avail_in = static_cast<uInt>(data.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  EXPECT_EQ(deflate(&z, Z_FINISH), Z_STREAM_END);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

}  // namespace

std::string MakeSamples(ScalarType type, const Dims& dims, uint64_t seed) {
  const size_t count = static_cast<size_t>(dims.Voxels());
  std::string out(count * ScalarSize(type), '\0');
  VisitScalarType(type, [&]<typename T>() {
    for (size_t i = 0; i < count; ++i) {
      const uint64_t h = Mix(seed * 0x100000001b3ull + i);
      T v;
      if constexpr (std::is_same_v<T, float>) {
        v = static_cast<float>(static_cast<int64_t>(h % 2000001) - 1000000) / 64.0f;
      } else {
        v = static_cast<T>(h);  // every bit pattern of the type occurs
      }
      std::memcpy(out.data() + i * sizeof(T), &v, sizeof(T));
    }
  });
  return out;
}

std::string EncodeSamples(const std::string& native, ScalarType type, Endian endian) {
  std::string out = native;
  const size_t elem = ScalarSize(type);
  if (endian != kNativeEndian) SwapBytesInPlace(out.data(), out.size() / elem, elem);
  return out;
}

std::string GzipCompress(const std::string& data) { return Deflate(data, 15 + 16); }
std::string ZlibCompress(const std::string& data) { return Deflate(data, 15); }

std::string ZstdCompress(const std::string& data) {
  std::string out(ZSTD_compressBound(data.size()), '\0');
  const size_t n = ZSTD_compress(out.data(), out.size(), data.data(), data.size(), 3);
  EXPECT_FALSE(ZSTD_isError(n));
  out.resize(n);
  return out;
}

void WriteFile(FileSystem* fs, const std::string& path, const std::string& data) {
  ASSERT_TRUE(fs->CreateDirs(ParentDir(path)).ok());
  auto file = fs->NewWritableFile(path);
  ASSERT_TRUE(file.ok()) << file.status().message();
  ASSERT_TRUE((*file)->Append(data.data(), data.size()).ok());
  ASSERT_TRUE((*file)->Close().ok());
}

::testing::AssertionResult ReadsVolume(VolumeSource* source, const std::string& expected) {
  const VolumeInfo& info = source->info();
  const int64_t nz = info.dims.z;
  const size_t slice = static_cast<size_t>(info.SliceBytes());
  if (static_cast<size_t>(info.TotalBytes()) != expected.size()) {
    return ::testing::AssertionFailure()
           << source->Describe() << ": " << info.TotalBytes() << " bytes, expected " << expected.size();
  }
  std::mt19937 rng(7);
  for (int64_t slab : {int64_t{1}, int64_t{2}, int64_t{3}, int64_t{5}, nz}) {
    std::vector<int64_t> starts;
    for (int64_t z = 0; z < nz; z += slab) starts.push_back(z);
    std::vector<std::vector<int64_t>> orders = {starts, starts, starts};
    std::reverse(orders[1].begin(), orders[1].end());
    std::shuffle(orders[2].begin(), orders[2].end(), rng);
    for (size_t o = 0; o < orders.size(); ++o) {
      for (int64_t z : orders[o]) {
        const int64_t count = std::min(slab, nz - z);
        std::string got(static_cast<size_t>(count) * slice, '\0');
        const Status status = source->ReadSlices(z, count, got.data());
        if (!status.ok()) {
          return ::testing::AssertionFailure()
                 << "slab " << slab << " order " << o << " z " << z << ": " << status.message();
        }
        if (got != expected.substr(static_cast<size_t>(z) * slice, got.size())) {
          return ::testing::AssertionFailure() << source->Describe() << ": slab " << slab << " order " << o
                                               << " z " << z << ": wrong bytes";
        }
      }
    }
  }
  return ::testing::AssertionSuccess();
}

Result<std::unique_ptr<VolumeSource>> Open(FileSystem* fs, const std::string& path, const RawLayout& layout) {
  SourceSpec spec;
  spec.path = path;
  spec.raw = layout;
  return OpenVolumeSource(fs, spec);
}

::testing::AssertionResult FailsWith(const Status& status, const std::vector<std::string>& words) {
  if (status.ok()) return ::testing::AssertionFailure() << "succeeded, expected an error";
  if (status.message().find('\n') != std::string::npos) {
    return ::testing::AssertionFailure() << "message is not one line: " << status.message();
  }
  for (const std::string& word : words) {
    if (status.message().find(word) == std::string::npos) {
      return ::testing::AssertionFailure() << "message '" << status.message() << "' lacks '" << word << "'";
    }
  }
  return ::testing::AssertionSuccess();
}

}  // namespace voxstore::testing
