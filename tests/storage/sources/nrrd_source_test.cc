#include "storage/sources/nrrd_source.h"

#include <gtest/gtest.h>

#include "tests/storage/sources/source_test_util.h"

namespace voxstore {
namespace {

using testing::FailsWith;
using testing::ReadsVolume;

using testing::Open;

std::string NrrdTypeName(ScalarType type) {
  switch (type) {
    case ScalarType::kUint8:
      return "uchar";
    case ScalarType::kUint16:
      return "ushort";
    case ScalarType::kInt16:
      return "short";
    case ScalarType::kFloat32:
      return "float";
  }
  return "";
}

std::string Header(ScalarType type, Endian endian, const std::string& encoding,
                   const std::string& extra = "") {
  return "NRRD0004\n# a comment\ntype: " + NrrdTypeName(type) +
         "\ndimension: 3\nsizes: 6 5 9\nendian: " + (endian == Endian::kBig ? "big" : "little") +
         "\nencoding: " + encoding + "\nspacings: 0.5 1 2.5\n" + "creator:=voxstore test\n" + extra;
}

const Dims kDims{6, 5, 9};

TEST(NrrdSourceTest, RoundTripsAttachedRawAndGzipInEveryTypeAndEndianness) {
  for (ScalarType type : testing::kAllTypes) {
    for (Endian endian : {Endian::kLittle, Endian::kBig}) {
      for (bool gzip : {false, true}) {
        SCOPED_TRACE(std::string(ScalarTypeName(type)) + (endian == Endian::kBig ? " big" : " little") +
                     (gzip ? " gzip" : " raw"));
        auto fs = NewMemoryFileSystem();
        const std::string native = testing::MakeSamples(type, kDims);
        const std::string stored = testing::EncodeSamples(native, type, endian);
        testing::WriteFile(fs.get(), "n/v.nrrd",
                           Header(type, endian, gzip ? "gzip" : "raw") + "\n" +
                               (gzip ? testing::GzipCompress(stored) : stored));
        auto source = Open(fs.get(), "n/v.nrrd");
        ASSERT_TRUE(source.ok()) << source.status().message();
        EXPECT_EQ((*source)->info().dims, kDims);
        EXPECT_EQ((*source)->info().type, type);
        EXPECT_EQ((*source)->info().spacing, (std::array<double, 3>{0.5, 1.0, 2.5}));
        EXPECT_EQ((*source)->Describe(), gzip ? "nrrd n/v.nrrd (gzip)" : "nrrd n/v.nrrd");
        EXPECT_TRUE(ReadsVolume(source->get(), native));
      }
    }
  }
}

TEST(NrrdSourceTest, RoundTripsDetachedHeadersRelativeToTheHeaderDirectory) {
  for (bool gzip : {false, true}) {
    auto fs = NewMemoryFileSystem();
    const std::string native = testing::MakeSamples(ScalarType::kUint16, kDims);
    const std::string stored = testing::EncodeSamples(native, ScalarType::kUint16, Endian::kBig);
    testing::WriteFile(fs.get(), "h/data/v.raw", gzip ? testing::GzipCompress(stored) : stored);
    testing::WriteFile(
        fs.get(), "h/head.nhdr",
        Header(ScalarType::kUint16, Endian::kBig, gzip ? "gz" : "raw", "data file: data/v.raw\n"));
    auto source = Open(fs.get(), "h/head.nhdr");
    ASSERT_TRUE(source.ok()) << source.status().message();
    EXPECT_TRUE(ReadsVolume(source->get(), native));
  }
}

TEST(NrrdSourceTest, ByteSkipAppliesToTheFileForRawAndToTheDecodedBytesForGzip) {
  const std::string native = testing::MakeSamples(ScalarType::kInt16, kDims);
  const std::string stored = testing::EncodeSamples(native, ScalarType::kInt16, Endian::kLittle);
  auto fs = NewMemoryFileSystem();
  testing::WriteFile(fs.get(), "s/raw.nrrd",
                     Header(ScalarType::kInt16, Endian::kLittle, "raw", "byte skip: 13\n") + "\n" +
                         std::string(13, 'j') + stored);
  testing::WriteFile(fs.get(), "s/gz.nrrd",
                     Header(ScalarType::kInt16, Endian::kLittle, "gzip", "byte skip: 13\n") + "\n" +
                         testing::GzipCompress(std::string(13, 'j') + stored));
  testing::WriteFile(fs.get(), "s/v.dat", std::string(101, 'j') + stored);
  testing::WriteFile(fs.get(), "s/end.nhdr",
                     Header(ScalarType::kInt16, Endian::kLittle, "raw", "byte skip: -1\ndata file: v.dat\n"));
  for (const char* path : {"s/raw.nrrd", "s/gz.nrrd", "s/end.nhdr"}) {
    SCOPED_TRACE(path);
    auto source = Open(fs.get(), path);
    ASSERT_TRUE(source.ok()) << source.status().message();
    EXPECT_TRUE(ReadsVolume(source->get(), native));
  }
}

TEST(NrrdSourceTest, AcceptsEveryTypeSpelling) {
  const std::pair<const char*, ScalarType> spellings[] = {
      {"uchar", ScalarType::kUint8},
      {"unsigned char", ScalarType::kUint8},
      {"uint8", ScalarType::kUint8},
      {"uint8_t", ScalarType::kUint8},
      {"ushort", ScalarType::kUint16},
      {"unsigned short", ScalarType::kUint16},
      {"unsigned short int", ScalarType::kUint16},
      {"uint16", ScalarType::kUint16},
      {"uint16_t", ScalarType::kUint16},
      {"short", ScalarType::kInt16},
      {"short int", ScalarType::kInt16},
      {"signed short", ScalarType::kInt16},
      {"signed short int", ScalarType::kInt16},
      {"int16", ScalarType::kInt16},
      {"int16_t", ScalarType::kInt16},
      {"float", ScalarType::kFloat32},
  };
  for (const auto& [spelling, type] : spellings) {
    auto fs = NewMemoryFileSystem();
    testing::WriteFile(fs.get(), "t.nrrd",
                       "NRRD0005\ntype: " + std::string(spelling) +
                           "\ndimension: 3\nsizes: 2 2 2\nendian: little\nencoding: raw\n\n" +
                           std::string(8 * ScalarSize(type), '\0'));
    auto source = Open(fs.get(), "t.nrrd");
    ASSERT_TRUE(source.ok()) << spelling << ": " << source.status().message();
    EXPECT_EQ((*source)->info().type, type) << spelling;
  }
}

TEST(NrrdSourceTest, FourDimensionalWithLeadingUnitAxisAndSpaceDirections) {
  auto fs = NewMemoryFileSystem();
  const std::string native = testing::MakeSamples(ScalarType::kFloat32, kDims);
  testing::WriteFile(
      fs.get(), "f.nrrd",
      "NRRD0004\r\ntype: float\r\ndimension: 4\r\nsizes: 1 6 5 9\r\nendian: little\r\n"
      "encoding: raw\r\nspace dimension: 3\r\nspace directions: none (0,2,0) (3,0,0) (0,0,-4)\r\n\r\n" +
          testing::EncodeSamples(native, ScalarType::kFloat32, Endian::kLittle));
  auto source = Open(fs.get(), "f.nrrd");
  ASSERT_TRUE(source.ok()) << source.status().message();
  EXPECT_EQ((*source)->info().dims, kDims);
  EXPECT_EQ((*source)->info().spacing, (std::array<double, 3>{2.0, 3.0, 4.0}));
  EXPECT_TRUE(ReadsVolume(source->get(), native));
}

TEST(NrrdSourceTest, SpaceOriginAndDirectionsAreTheWorldFrame) {
  auto fs = NewMemoryFileSystem();
  const std::string native = testing::MakeSamples(ScalarType::kUint8, kDims);
  testing::WriteFile(fs.get(), "w.nrrd",
                     "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 6 5 9\nencoding: raw\n"
                     "space: left-posterior-superior\nspace directions: (0.6,0.8,0) (-1.6,1.2,0) (0,0,-2.5)\n"
                     "space origin: (10.5,-3,44)\n\n" + native);
  auto source = Open(fs.get(), "w.nrrd");
  ASSERT_TRUE(source.ok()) << source.status().message();
  const VolumeInfo& info = (*source)->info();
  EXPECT_EQ(info.spacing, (std::array<double, 3>{1.0, 2.0, 2.5}));
  ASSERT_TRUE(info.world.has_value());
  EXPECT_EQ(info.world->space, "LPS");
  // Column a of the affine is axis a's direction; the last column the origin.
  EXPECT_EQ(info.world->voxel_to_world,
            (std::array<double, 12>{0.6, -1.6, 0, 10.5, 0.8, 1.2, 0, -3, 0, 0, -2.5, 44}));
  EXPECT_TRUE(ReadsVolume(source->get(), native));

  testing::WriteFile(fs.get(), "s.nrrd", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 6 5 9\nencoding: raw\n"
                                         "spacings: 1 2 3\n\n" + native);
  auto spaced = Open(fs.get(), "s.nrrd");
  ASSERT_TRUE(spaced.ok()) << spaced.status().message();
  EXPECT_FALSE((*spaced)->info().world.has_value()) << "spacings alone place nothing";
}

TEST(NrrdSourceTest, MalformedFieldsNameTheFieldAndLine) {
  auto fs = NewMemoryFileSystem();
  testing::WriteFile(fs.get(), "head.nhdr",
                     "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 8 8\nencoding: raw\ndata file: d.raw\n");
  auto source = Open(fs.get(), "head.nhdr");
  ASSERT_FALSE(source.ok());
  EXPECT_EQ(source.status().message(), "head.nhdr:4: field 'sizes': expected 3 integers");

  const std::pair<std::string, std::vector<std::string>> cases[] = {
      {"NRRD0004\ntype: uchar\ndimension: 3\nencoding: raw\n\n", {"x.nrrd:5:", "field 'sizes'", "missing"}},
      {"NRRD0004\ntype: uchar\nsizes: 2 2 2\nencoding: raw\n\n",
       {"x.nrrd:5:", "field 'dimension'", "missing"}},
      {"NRRD0004\ntype: ushort\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n\n",
       {"field 'endian'", "missing"}},
      {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\n\n", {"field 'encoding'", "missing"}},
      {"NRRD0004\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n\n", {"field 'type'", "missing"}},
      {"NRRD0004\ntype: uchar\ndimension: three\n", {"x.nrrd:3:", "field 'dimension'"}},
      {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 x 2\n", {"x.nrrd:4:", "field 'sizes'"}},
      {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 1 2\nencoding: raw\n\n",
       {"x.nrrd:4:", "sizes", "2x1x2"}},
      {"NRRD0004\ntype: ushort\nendian: middle\n", {"x.nrrd:3:", "field 'endian'", "little or big"}},
      {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\nspacings: 1 1\n\n",
       {"x.nrrd:6:", "field 'spacings'", "3 entries"}},
      {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\nspace directions: (1,0,0) "
       "(0,1,0\n\n",
       {"x.nrrd:6:", "field 'space directions'"}},
      {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\nspace origin: (1,2)\n\n",
       {"x.nrrd:6:", "field 'space origin'", "3 numbers"}},
      {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\nspace directions: (1,0) (0,1) (1,1)\n\n",
       {"x.nrrd:6:", "field 'space directions'", "3 finite numbers"}},
      {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: gzip\nbyte skip: -1\n\n",
       {"x.nrrd:6:", "field 'byte skip'", "raw"}},
      {"NRRD0004\ntype: uchar\nno colon here\n", {"x.nrrd:3:", "field: value"}},
      {"NRRX0004\ntype: uchar\n", {"x.nrrd:1:", "NRRD"}},
  };
  for (const auto& [text, words] : cases) {
    testing::WriteFile(fs.get(), "x.nrrd", text);
    EXPECT_TRUE(FailsWith(Open(fs.get(), "x.nrrd").status(), words)) << text;
  }
}

TEST(NrrdSourceTest, DetachedHeaderWithoutDataFileIsAnError) {
  auto fs = NewMemoryFileSystem();
  testing::WriteFile(fs.get(), "d.nhdr",
                     "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n");
  EXPECT_TRUE(FailsWith(Open(fs.get(), "d.nhdr").status(), {"d.nhdr:5:", "field 'data file'", "missing"}));
}

TEST(NrrdSourceTest, UnsupportedTypeEncodingAndShapeAreNamed) {
  auto fs = NewMemoryFileSystem();
  const std::pair<std::string, std::string> cases[] = {
      {"type: double\ndimension: 3\nsizes: 2 2 2\nencoding: raw\nendian: little\n", "type 'double'"},
      {"type: signed char\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n", "type 'signed char'"},
      {"type: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: bzip2\n", "encoding 'bzip2'"},
      {"type: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: ascii\n", "encoding 'ascii'"},
      {"type: uchar\ndimension: 2\nsizes: 2 2\nencoding: raw\n", "dimension 2"},
      {"type: uchar\ndimension: 4\nsizes: 3 2 2 2\nencoding: raw\n", "leading axis of size 1"},
      {"type: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\nline skip: 2\n", "line skip"},
      {"type: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\ndata file: LIST\n", "multi-file"},
  };
  for (const auto& [fields, words] : cases) {
    testing::WriteFile(fs.get(), "u.nrrd", "NRRD0004\n" + fields + "\n" + std::string(64, '\0'));
    const Status status = Open(fs.get(), "u.nrrd").status();
    EXPECT_TRUE(FailsWith(status, {"u.nrrd:", words})) << fields;
    EXPECT_EQ(status.code(), Status::Code::kUnsupported) << fields;
  }
}

TEST(NrrdSourceTest, ShortDataAndTruncatedGzipNameTheFile) {
  auto fs = NewMemoryFileSystem();
  testing::WriteFile(fs.get(), "h/s.nhdr",
                     Header(ScalarType::kUint16, Endian::kLittle, "raw", "data file: s.raw\n"));
  testing::WriteFile(fs.get(), "h/s.raw", std::string(100, '\0'));
  EXPECT_TRUE(FailsWith(Open(fs.get(), "h/s.nhdr").status(), {"h/s.raw", "size 100 bytes", "at least 540"}));

  const std::string stored = testing::MakeSamples(ScalarType::kUint16, kDims);
  const std::string packed = testing::GzipCompress(stored);
  testing::WriteFile(
      fs.get(), "h/t.nrrd",
      Header(ScalarType::kUint16, Endian::kLittle, "gzip") + "\n" + packed.substr(0, packed.size() / 2));
  auto source = Open(fs.get(), "h/t.nrrd");
  ASSERT_TRUE(source.ok()) << source.status().message();
  std::string all(stored.size(), '\0');
  EXPECT_TRUE(FailsWith((*source)->ReadSlices(0, kDims.z, all.data()), {"h/t.nrrd", "gzip"}));

  testing::WriteFile(fs.get(), "h/missing.nhdr",
                     Header(ScalarType::kUint16, Endian::kLittle, "raw", "data file: nowhere.raw\n"));
  EXPECT_TRUE(FailsWith(Open(fs.get(), "h/missing.nhdr").status(), {"h/nowhere.raw"}));
}

}  // namespace
}  // namespace voxstore
