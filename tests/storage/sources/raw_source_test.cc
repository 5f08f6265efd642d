#include "storage/sources/raw_source.h"

#include <gtest/gtest.h>

#include "storage/testing_file_system.h"
#include "tests/storage/sources/source_test_util.h"
#include "tests/support/test_support.h"

namespace voxstore {
namespace {

using testing::FailsWith;
using testing::ReadsVolume;

struct Variant {
  const char* suffix;  // file name ending, selects the codec
  std::string (*encode)(const std::string&);
};

std::string Identity(const std::string& s) { return s; }

const Variant kVariants[] = {
    {".raw", Identity}, {".raw.zst", testing::ZstdCompress}, {".raw.gz", testing::GzipCompress}};

using testing::Open;

TEST(RawFileNameTest, ParsesDimsAndTypeFromTheConvention) {
  auto bonsai = ParseRawFileName("data/bonsai/bonsai_256x256x256_uint8.raw.zst");
  ASSERT_TRUE(bonsai.has_value());
  EXPECT_EQ(bonsai->dims, (Dims{256, 256, 256}));
  EXPECT_EQ(bonsai->type, ScalarType::kUint8);
  auto pcasl = ParseRawFileName("pcasl_52x68x20_uint16_t00.raw.zst");
  ASSERT_TRUE(pcasl.has_value());
  EXPECT_EQ(pcasl->dims, (Dims{52, 68, 20}));
  EXPECT_EQ(pcasl->type, ScalarType::kUint16);
  auto two_underscores = ParseRawFileName("vhf_head_ct_512x512x234_float32.raw");
  ASSERT_TRUE(two_underscores.has_value());
  EXPECT_EQ(two_underscores->type, ScalarType::kFloat32);
  EXPECT_EQ(two_underscores->dims, (Dims{512, 512, 234}));
}

TEST(RawFileNameTest, RejectsNamesOutsideTheConvention) {
  EXPECT_FALSE(ParseRawFileName("volume.raw").has_value());
  EXPECT_FALSE(ParseRawFileName("a_8x8_uint8.raw").has_value());
  EXPECT_FALSE(ParseRawFileName("a_8x8x8_int32.raw").has_value());
  EXPECT_FALSE(ParseRawFileName("a_8x8x8_uint8x.raw").has_value());
  EXPECT_FALSE(ParseRawFileName("dir_8x8x8_uint8/volume.raw").has_value());
}

TEST(RawSourceTest, RoundTripsEveryTypeEndiannessCodecAndHeader) {
  const Dims dims{7, 5, 11};
  for (ScalarType type : testing::kAllTypes) {
    for (Endian endian : {Endian::kLittle, Endian::kBig}) {
      for (const Variant& variant : kVariants) {
        for (uint64_t header : {uint64_t{0}, uint64_t{37}}) {
          SCOPED_TRACE(std::string(ScalarTypeName(type)) + (endian == Endian::kBig ? " big " : " little ") +
                       variant.suffix + " header " + std::to_string(header));
          auto fs = NewMemoryFileSystem();
          const std::string native = testing::MakeSamples(type, dims);
          const std::string path = std::string("vol/v") + variant.suffix;
          testing::WriteFile(
              fs.get(), path,
              variant.encode(std::string(header, 'h') + testing::EncodeSamples(native, type, endian)));
          RawLayout layout;
          layout.dims = dims;
          layout.type = type;
          layout.endian = endian;
          layout.header_bytes = header;
          layout.spacing = {0.5, 0.25, 2.0};
          auto source = Open(fs.get(), path, layout);
          ASSERT_TRUE(source.ok()) << source.status().message();
          EXPECT_EQ((*source)->info().dims, dims);
          EXPECT_EQ((*source)->info().type, type);
          EXPECT_EQ((*source)->info().spacing, layout.spacing);
          EXPECT_TRUE(ReadsVolume(source->get(), native));
        }
      }
    }
  }
}

TEST(RawSourceTest, TakesDimsAndTypeFromTheFileNameWhenNotGiven) {
  auto fs = NewMemoryFileSystem();
  const Dims dims{6, 4, 5};
  const std::string native = testing::MakeSamples(ScalarType::kInt16, dims);
  testing::WriteFile(fs.get(), "d/scan_6x4x5_int16.raw.zst", testing::ZstdCompress(native));
  auto source = Open(fs.get(), "d/scan_6x4x5_int16.raw.zst");
  ASSERT_TRUE(source.ok()) << source.status().message();
  EXPECT_EQ((*source)->info().dims, dims);
  EXPECT_EQ((*source)->info().type, ScalarType::kInt16);
  EXPECT_EQ((*source)->Describe(), "raw d/scan_6x4x5_int16.raw.zst (zstd)");
  EXPECT_TRUE(ReadsVolume(source->get(), native));
}

TEST(RawSourceTest, ReadsThroughThePosixFileSystem) {
  testing::ScratchDir dir;
  const Dims dims{9, 8, 7};
  const std::string native = testing::MakeSamples(ScalarType::kUint16, dims);
  testing::WriteFile(DefaultFileSystem(), dir.File("v_9x8x7_uint16.raw"), native);
  testing::WriteFile(DefaultFileSystem(), dir.File("v_9x8x7_uint16.raw.zst"), testing::ZstdCompress(native));
  for (const char* name : {"v_9x8x7_uint16.raw", "v_9x8x7_uint16.raw.zst"}) {
    auto source = Open(DefaultFileSystem(), dir.File(name));
    ASSERT_TRUE(source.ok()) << source.status().message();
    EXPECT_TRUE(ReadsVolume(source->get(), native));
  }
}

// Bytes the reads through `fs` asked for so far.
uint64_t BytesRead(const RecordingFileSystem& fs) {
  uint64_t total = 0;
  for (const ReadRecord& r : fs.reads()) total += r.length;
  return total;
}

TEST(RawSourceTest, StreamsSlabsInsteadOfLoadingTheVolume) {
  auto base = NewMemoryFileSystem();
  RecordingFileSystem fs(base.get());
  const Dims dims{128, 128, 64};  // 2 MiB of incompressible uint16 samples
  const std::string native = testing::MakeSamples(ScalarType::kUint16, dims);
  testing::WriteFile(&fs, "v_128x128x64_uint16.raw", native);
  testing::WriteFile(&fs, "v_128x128x64_uint16.raw.zst", testing::ZstdCompress(native));
  const uint64_t slice_bytes = 128 * 128 * 2;
  std::string slice(slice_bytes, '\0');

  auto plain = Open(&fs, "v_128x128x64_uint16.raw");
  ASSERT_TRUE(plain.ok());
  ASSERT_TRUE((*plain)->ReadSlices(3, 1, slice.data()).ok());
  EXPECT_EQ(BytesRead(fs), slice_bytes);

  auto zst = Open(&fs, "v_128x128x64_uint16.raw.zst");
  ASSERT_TRUE(zst.ok());
  const uint64_t before = BytesRead(fs);
  ASSERT_TRUE((*zst)->ReadSlices(0, 1, slice.data()).ok());
  EXPECT_LT(BytesRead(fs) - before, native.size() / 4);
  EXPECT_EQ(slice, native.substr(0, slice_bytes));
}

TEST(RawSourceTest, WrongSizeNamesBothNumbers) {
  auto fs = NewMemoryFileSystem();
  testing::WriteFile(fs.get(), "x.raw", std::string(1000, '\0'));
  RawLayout layout;
  layout.dims = Dims{8, 8, 8};
  layout.type = ScalarType::kUint16;
  auto source = Open(fs.get(), "x.raw", layout);
  ASSERT_FALSE(source.ok());
  EXPECT_EQ(source.status().message(),
            "x.raw: size 1000 bytes, expected 1024 (8x8x8 uint16 + 0 header bytes)");
}

TEST(RawSourceTest, HeaderBytesCountInTheExpectedSize) {
  auto fs = NewMemoryFileSystem();
  testing::WriteFile(fs.get(), "v_4x4x4_uint8.raw", std::string(64, '\0'));
  RawLayout layout;
  layout.header_bytes = 16;
  EXPECT_TRUE(FailsWith(Open(fs.get(), "v_4x4x4_uint8.raw", layout).status(),
                        {"v_4x4x4_uint8.raw", "size 64 bytes", "expected 80", "16 header bytes"}));
}

TEST(RawSourceTest, UnknownDimsOrTypeAreErrors) {
  auto fs = NewMemoryFileSystem();
  testing::WriteFile(fs.get(), "volume.raw", std::string(64, '\0'));
  EXPECT_TRUE(FailsWith(Open(fs.get(), "volume.raw").status(), {"volume.raw", "dims unknown"}));
  RawLayout layout;
  layout.dims = Dims{4, 4, 4};
  EXPECT_TRUE(FailsWith(Open(fs.get(), "volume.raw", layout).status(), {"volume.raw", "type unknown"}));
  layout.type = ScalarType::kUint8;
  layout.dims = Dims{4, 1, 4};
  EXPECT_TRUE(FailsWith(Open(fs.get(), "volume.raw", layout).status(), {"volume.raw", "4x1x4"}));
}

TEST(RawSourceTest, MissingFileIsNotFound) {
  auto fs = NewMemoryFileSystem();
  for (const char* path : {"gone_4x4x4_uint8.raw", "gone.raw", "gone.nrrd", "gone.mha"}) {
    const Status status = Open(fs.get(), path).status();
    EXPECT_TRUE(FailsWith(status, {path, "no such file"}));
    EXPECT_EQ(status.code(), Status::Code::kNotFound);
  }
}

TEST(RawSourceTest, TruncatedCompressedDataIsAOneLineError) {
  for (const Variant& variant : {kVariants[1], kVariants[2]}) {
    auto fs = NewMemoryFileSystem();
    const Dims dims{16, 16, 16};
    const std::string native = testing::MakeSamples(ScalarType::kUint16, dims);
    const std::string packed = variant.encode(native);
    const std::string path = std::string("t_16x16x16_uint16") + variant.suffix;
    testing::WriteFile(fs.get(), path, packed.substr(0, packed.size() / 2));
    auto source = Open(fs.get(), path);
    ASSERT_TRUE(source.ok()) << source.status().message();
    std::string all(native.size(), '\0');
    EXPECT_TRUE(FailsWith((*source)->ReadSlices(0, 16, all.data()), {path}));
    // The failure is not sticky: the first slices are still readable afterwards.
    EXPECT_TRUE((*source)->ReadSlices(0, 1, all.data()).ok());
  }
}

TEST(RawSourceTest, CorruptCompressedDataIsAnError) {
  auto fs = NewMemoryFileSystem();
  const std::string native = testing::MakeSamples(ScalarType::kUint8, Dims{16, 16, 16});
  std::string packed = testing::ZstdCompress(native);
  for (size_t i = 8; i < packed.size(); i += 7) packed[i] = static_cast<char>(packed[i] ^ 0x5a);
  testing::WriteFile(fs.get(), "c_16x16x16_uint8.raw.zst", packed);
  auto source = Open(fs.get(), "c_16x16x16_uint8.raw.zst");
  ASSERT_TRUE(source.ok());
  std::string all(native.size(), '\0');
  EXPECT_TRUE(FailsWith((*source)->ReadSlices(0, 16, all.data()), {"c_16x16x16_uint8.raw.zst"}));
}

TEST(RawSourceTest, CompressedDataLongerThanTheDimsIsAnError) {
  auto fs = NewMemoryFileSystem();
  const std::string native = testing::MakeSamples(ScalarType::kUint8, Dims{8, 8, 9});
  testing::WriteFile(fs.get(), "l_8x8x8_uint8.raw.zst", testing::ZstdCompress(native));
  auto source = Open(fs.get(), "l_8x8x8_uint8.raw.zst");
  ASSERT_TRUE(source.ok());
  std::string all(512, '\0');
  EXPECT_TRUE((*source)->ReadSlices(0, 4, all.data()).ok());
  EXPECT_TRUE(FailsWith((*source)->ReadSlices(4, 4, all.data()), {"l_8x8x8_uint8.raw.zst", "longer", "512"}));
}

TEST(RawSourceTest, SlabsOutsideTheVolumeAreRejected) {
  auto fs = NewMemoryFileSystem();
  testing::WriteFile(fs.get(), "r_4x4x4_uint8.raw", std::string(64, '\0'));
  auto source = Open(fs.get(), "r_4x4x4_uint8.raw");
  ASSERT_TRUE(source.ok());
  std::string buf(64, '\0');
  EXPECT_EQ((*source)->ReadSlices(3, 2, buf.data()).code(), Status::Code::kInvalidArgument);
  EXPECT_EQ((*source)->ReadSlices(-1, 1, buf.data()).code(), Status::Code::kInvalidArgument);
}

TEST(OpenVolumeSourceTest, DirectoryWithoutPatternIsAnError) {
  auto fs = NewMemoryFileSystem();
  ASSERT_TRUE(fs->CreateDirs("stack").ok());
  EXPECT_TRUE(FailsWith(Open(fs.get(), "stack").status(), {"stack", "directory", "pattern"}));
}

}  // namespace
}  // namespace voxstore
