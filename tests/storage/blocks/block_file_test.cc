#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "storage/blocks/block_file_reader.h"
#include "storage/blocks/block_file_writer.h"
#include "storage/blocks/block_format.h"
#include "tests/render/test_volumes.h"

namespace voxstore {
namespace {

using testing::ArrayVolumeSource;

// Rewrites byte `offset` of `path` with its complement.
void FlipByte(FileSystem* fs, const std::string& path, uint64_t offset) {
  std::string data = ReadFileToString(fs, path).value();
  data[offset] = static_cast<char>(~data[offset]);
  auto file = fs->NewWritableFile(path).value();
  ASSERT_TRUE(file->Append(data.data(), data.size()).ok());
  ASSERT_TRUE(file->Close().ok());
}

template <typename T>
void ExpectBlocksMatchVolume(const ArrayVolumeSource<T>& source, const BlockFileReader& reader) {
  const BlockGrid& grid = reader.grid();
  const Dims d = source.info().dims;
  std::vector<T> values(grid.ValueCount());
  for (uint32_t id = 0; id < grid.total(); ++id) {
    ASSERT_TRUE(reader.ReadBlock(id, values.data()).ok());
    auto o = grid.Origin(id);
    auto ext = grid.CellExtent(id);
    double lo = 1e300, hi = -1e300;
    size_t n = 0;
    for (int z = 0; z <= grid.b(); ++z)
      for (int y = 0; y <= grid.b(); ++y)
        for (int x = 0; x <= grid.b(); ++x) {
          const T expected = source.At(std::min<int64_t>(o[0] + x, d.x - 1), std::min<int64_t>(o[1] + y, d.y - 1),
                                       std::min<int64_t>(o[2] + z, d.z - 1));
          ASSERT_EQ(values[n++], expected) << "block " << id << " vertex " << x << "," << y << "," << z;
          if (x <= ext[0] && y <= ext[1] && z <= ext[2]) {
            lo = std::min<double>(lo, expected);
            hi = std::max<double>(hi, expected);
          }
        }
    EXPECT_EQ(reader.entry(id).vmin, lo);
    EXPECT_EQ(reader.entry(id).vmax, hi);
    EXPECT_EQ(reader.entry(id).constant(), lo == hi);
  }
}

TEST(BlockFileTest, RoundTripsPartialBlocksOfEveryTypeAndSize) {
  auto fs = NewMemoryFileSystem();
  const Dims d{23, 18, 13};
  for (int b : {4, 8}) {
    ArrayVolumeSource<uint8_t> u8(d, testing::WavyField(d, 5));
    ASSERT_TRUE(BlockFileWriter::Write(fs.get(), "u8.vxb", &u8, b).ok());
    auto r8 = BlockFileReader::Open(fs.get(), "u8.vxb");
    ASSERT_TRUE(r8.ok()) << r8.status().message();
    EXPECT_EQ((*r8)->grid().counts(), (Dims{(22 + b - 1) / b, (17 + b - 1) / b, (12 + b - 1) / b}));
    ExpectBlocksMatchVolume(u8, **r8);
    EXPECT_EQ(u8.slices_read(), d.z) << "every slice is read exactly once";

    ArrayVolumeSource<int16_t> i16(d, testing::SampleField<int16_t>(d, [](double x, double y, double z) {
                                     return 100.0 * x - 70.0 * y + z * z - 900.0;
                                   }));
    ASSERT_TRUE(BlockFileWriter::Write(fs.get(), "i16.vxb", &i16, b).ok());
    ExpectBlocksMatchVolume(i16, *BlockFileReader::Open(fs.get(), "i16.vxb").value());

    ArrayVolumeSource<float> f32(d, testing::SphereDistance(d, 11.3, 8.2, 6.1));
    ASSERT_TRUE(BlockFileWriter::Write(fs.get(), "f32.vxb", &f32, b).ok());
    auto rf = BlockFileReader::Open(fs.get(), "f32.vxb").value();
    ExpectBlocksMatchVolume(f32, *rf);
    std::vector<float> as_float(rf->grid().ValueCount());
    ASSERT_TRUE(rf->ReadBlockAsFloat(3, as_float.data()).ok());
  }
}

TEST(BlockFileTest, ReadsNarrowTypesAsFloat) {
  auto fs = NewMemoryFileSystem();
  const Dims d{17, 9, 9};
  ArrayVolumeSource<uint16_t> src(d, testing::SampleField<uint16_t>(d, [](double x, double y, double z) {
                                    return 1000.0 * x + 30.0 * y + z;
                                  }));
  ASSERT_TRUE(BlockFileWriter::Write(fs.get(), "v.vxb", &src, 8).ok());
  auto reader = BlockFileReader::Open(fs.get(), "v.vxb").value();
  std::vector<uint16_t> raw(reader->grid().ValueCount());
  std::vector<float> widened(raw.size());
  for (uint32_t id = 0; id < reader->grid().total(); ++id) {
    ASSERT_TRUE(reader->ReadBlock(id, raw.data()).ok());
    ASSERT_TRUE(reader->ReadBlockAsFloat(id, widened.data()).ok());
    for (size_t i = 0; i < raw.size(); ++i) ASSERT_EQ(widened[i], static_cast<float>(raw[i]));
  }
}

TEST(BlockFileTest, StoresConstantBlocksWithoutPayload) {
  auto fs = NewMemoryFileSystem();
  const Dims d{17, 17, 33};  // 2 x 2 x 4 blocks of 8
  ArrayVolumeSource<uint8_t> src(d, testing::WavyField(d, 17));  // the first two block layers are 0
  auto summary = BlockFileWriter::Write(fs.get(), "v.vxb", &src, 8);
  ASSERT_TRUE(summary.ok());
  EXPECT_EQ(summary->blocks, 16);
  EXPECT_EQ(summary->constant_blocks, 8);
  const uint64_t payload = 9 * 9 * 9;
  EXPECT_EQ(summary->file_bytes,
            kBlockFileHeaderBytes + 8 * payload + 16 * kBlockTableEntryBytes + kBlockFileFooterBytes);
  EXPECT_EQ(fs->GetFileSize("v.vxb").value(), summary->file_bytes);
  EXPECT_FALSE(fs->FileExists("v.vxb.tmp"));
  auto reader = BlockFileReader::Open(fs.get(), "v.vxb").value();
  std::vector<uint8_t> values(payload, 7);
  ASSERT_TRUE(reader->ReadBlock(0, values.data()).ok());
  EXPECT_TRUE(std::all_of(values.begin(), values.end(), [](uint8_t v) { return v == 0; }));
}

TEST(BlockFileTest, RejectsBadBlockSize) {
  auto fs = NewMemoryFileSystem();
  const Dims d{9, 9, 9};
  ArrayVolumeSource<uint8_t> src(d, testing::WavyField(d));
  auto result = BlockFileWriter::Write(fs.get(), "v.vxb", &src, 6);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.status().message(), "v.vxb: block size 6: expected 4 or 8");
}

class BlockFileCorruptionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ArrayVolumeSource<uint8_t> src(d_, testing::WavyField(d_));
    ASSERT_TRUE(fs_->CreateDirs("vol").ok());
    ASSERT_TRUE(BlockFileWriter::Write(fs_.get(), "vol/blocks.vxb", &src, 4).ok());
  }
  std::unique_ptr<FileSystem> fs_ = NewMemoryFileSystem();
  Dims d_{13, 9, 9};  // 3 x 2 x 2 blocks of 4
};

TEST_F(BlockFileCorruptionTest, NamesTheBlockWhosePayloadIsDamaged) {
  auto reader = BlockFileReader::Open(fs_.get(), "vol/blocks.vxb").value();
  const uint32_t id = 7;  // (1,0,1)
  ASSERT_FALSE(reader->entry(id).constant());
  FlipByte(fs_.get(), "vol/blocks.vxb", reader->entry(id).payload_offset + 20);
  reader = BlockFileReader::Open(fs_.get(), "vol/blocks.vxb").value();
  std::vector<uint8_t> values(reader->grid().ValueCount());
  EXPECT_TRUE(reader->ReadBlock(6, values.data()).ok());
  Status s = reader->ReadBlock(id, values.data());
  EXPECT_EQ(s.code(), Status::Code::kCorruption);
  EXPECT_EQ(s.message(), "vol/blocks.vxb: block 7 (1,0,1) checksum mismatch");
}

TEST_F(BlockFileCorruptionTest, RejectsDamagedHeaderTableAndTruncation) {
  const uint64_t size = fs_->GetFileSize("vol/blocks.vxb").value();
  std::string original = ReadFileToString(fs_.get(), "vol/blocks.vxb").value();

  FlipByte(fs_.get(), "vol/blocks.vxb", 20);
  EXPECT_EQ(BlockFileReader::Open(fs_.get(), "vol/blocks.vxb").status().message(),
            "vol/blocks.vxb: header checksum mismatch");

  ASSERT_TRUE(WriteFileAtomically(fs_.get(), "vol/blocks.vxb", original).ok());
  FlipByte(fs_.get(), "vol/blocks.vxb", size - kBlockFileFooterBytes - 5);
  EXPECT_EQ(BlockFileReader::Open(fs_.get(), "vol/blocks.vxb").status().message(),
            "vol/blocks.vxb: block table checksum mismatch");

  ASSERT_TRUE(WriteFileAtomically(fs_.get(), "vol/blocks.vxb", original.substr(0, size - 40)).ok());
  auto truncated = BlockFileReader::Open(fs_.get(), "vol/blocks.vxb");
  EXPECT_EQ(truncated.status().code(), Status::Code::kCorruption);
  EXPECT_EQ(truncated.status().message().find('\n'), std::string::npos);
}

}  // namespace
}  // namespace voxstore
