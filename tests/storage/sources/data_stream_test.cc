#include "storage/sources/data_stream.h"

#include <gtest/gtest.h>

#include "storage/testing_file_system.h"
#include "tests/storage/sources/source_test_util.h"

namespace voxstore {
namespace {

// Reads decoded bytes [from, from + n) through a stream of its own, as each step of a 4-D series
// opens its volume; returns the file offsets the stream read, in order.
std::vector<uint64_t> ReadThroughNewStream(RecordingFileSystem* fs, Codec codec, uint64_t from, size_t n,
                                           const std::string& expected) {
  fs->Clear();
  auto stream = OpenDataStream(fs, "v.gz", 0, codec);
  EXPECT_TRUE(stream.ok()) << stream.status().message();
  std::string got(n, '\0');
  EXPECT_TRUE((*stream)->ReadAt(from, got.data(), n).ok());
  EXPECT_EQ(got, expected.substr(from, n)) << "bytes at " << from;
  std::vector<uint64_t> offsets;
  for (const ReadRecord& r : fs->ReadsOf("v.gz")) offsets.push_back(r.offset);
  return offsets;
}

// Four "volumes" of 1 MiB each: enough compressed input that the decoder reads the file in
// several calls, so a restart shows as a read of offset 0.
std::string Volumes() {
  std::string data(4 << 20, '\0');
  uint32_t x = 12345;
  for (char& c : data) c = static_cast<char>((x = x * 1103515245 + 12345) >> 24);
  return data;
}

TEST(DataStreamTest, KeptDecoderContinuesWhereTheLastStreamStopped) {
  const std::string data = Volumes();
  const size_t volume = data.size() / 4;
  for (Codec codec : {Codec::kGzip, Codec::kZstd}) {
    auto memory = NewMemoryFileSystem();
    testing::WriteFile(memory.get(), "v.gz", codec == Codec::kGzip ? testing::GzipCompress(data)
                                                                  : testing::ZstdCompress(data));
    RecordingFileSystem fs(memory.get());
    {
      const KeepDecoderScope keep;
      ReadThroughNewStream(&fs, codec, 0, volume, data);
      for (size_t t = 1; t < 4; ++t) {
        // A look at the file's first bytes between two volumes (as the NIfTI reader's check of the
        // header) decodes them afresh and leaves the further-along decoder kept.
        EXPECT_EQ(ReadThroughNewStream(&fs, codec, 0, 4, data).front(), 0u);
        const std::vector<uint64_t> reads = ReadThroughNewStream(&fs, codec, t * volume, volume, data);
        ASSERT_FALSE(reads.empty());
        EXPECT_GT(reads.front(), 0u) << "volume " << t << " went on from volume " << t - 1 << "'s position";
      }
      // Behind the kept position: the stream restarts and still reads the right bytes.
      EXPECT_EQ(ReadThroughNewStream(&fs, codec, 0, volume, data).front(), 0u);
    }
    // Without a scope every stream decodes from the file's start.
    ReadThroughNewStream(&fs, codec, 0, volume, data);
    EXPECT_EQ(ReadThroughNewStream(&fs, codec, volume, volume, data).front(), 0u);
  }
}

TEST(DataStreamTest, KeptDecoderIsOnlyForTheSameFileStartAndCodec) {
  const std::string data = Volumes();
  auto memory = NewMemoryFileSystem();
  testing::WriteFile(memory.get(), "v.gz", testing::GzipCompress(data));
  testing::WriteFile(memory.get(), "w.gz", testing::GzipCompress(data.substr(7)));
  RecordingFileSystem fs(memory.get());
  const KeepDecoderScope keep;
  ReadThroughNewStream(&fs, Codec::kGzip, 0, data.size() / 2, data);
  auto other = OpenDataStream(&fs, "w.gz", 0, Codec::kGzip);  // takes nothing of v.gz's decoder
  ASSERT_TRUE(other.ok());
  std::string got(16, '\0');
  ASSERT_TRUE((*other)->ReadAt(0, got.data(), got.size()).ok());
  EXPECT_EQ(got, data.substr(7, 16));
}

}  // namespace
}  // namespace voxstore
