#include "storage/sources/metaimage_source.h"

#include <gtest/gtest.h>

#include "tests/storage/sources/source_test_util.h"

namespace voxstore {
namespace {

using testing::FailsWith;
using testing::ReadsVolume;

using testing::Open;

std::string MetTypeName(ScalarType type) {
  switch (type) {
    case ScalarType::kUint8:
      return "MET_UCHAR";
    case ScalarType::kUint16:
      return "MET_USHORT";
    case ScalarType::kInt16:
      return "MET_SHORT";
    case ScalarType::kFloat32:
      return "MET_FLOAT";
  }
  return "";
}

const Dims kDims{5, 7, 8};

// A header up to (not including) ElementDataFile.
std::string Header(ScalarType type, const std::string& extra = "") {
  return "ObjectType = Image\nNDims = 3\nDimSize = 5 7 8\nElementType = " + MetTypeName(type) +
         "\nElementSpacing = 0.75 0.75 1.5\nOffset = 0 0 0\n" + extra;
}

TEST(MetaImageSourceTest, RoundTripsMhdAndMhaInEveryTypeEndiannessAndCompression) {
  for (ScalarType type : testing::kAllTypes) {
    for (Endian endian : {Endian::kLittle, Endian::kBig}) {
      for (bool compressed : {false, true}) {
        for (bool local : {false, true}) {
          SCOPED_TRACE(std::string(ScalarTypeName(type)) + (endian == Endian::kBig ? " big" : " little") +
                       (compressed ? " zlib" : " raw") + (local ? " mha" : " mhd"));
          auto fs = NewMemoryFileSystem();
          const std::string native = testing::MakeSamples(type, kDims);
          const std::string stored = testing::EncodeSamples(native, type, endian);
          const std::string data = compressed ? testing::ZlibCompress(stored) : stored;
          // The two spellings of the byte-order field alternate with the endianness.
          const std::string msb =
              std::string(endian == Endian::kBig ? "ElementByteOrderMSB" : "BinaryDataByteOrderMSB") + " = " +
              (endian == Endian::kBig ? "True" : "False") + "\n";
          const std::string header = Header(
              type, msb + "BinaryData = True\nCompressedData = " + (compressed ? "True" : "False") + "\n");
          std::string path;
          if (local) {
            path = "m/v.mha";
            testing::WriteFile(fs.get(), path, header + "ElementDataFile = LOCAL\n" + data);
          } else {
            path = "m/v.mhd";
            testing::WriteFile(fs.get(), path, header + "ElementDataFile = sub/v.raw\n");
            testing::WriteFile(fs.get(), "m/sub/v.raw", data);
          }
          auto source = Open(fs.get(), path);
          ASSERT_TRUE(source.ok()) << source.status().message();
          EXPECT_EQ((*source)->info().dims, kDims);
          EXPECT_EQ((*source)->info().type, type);
          EXPECT_EQ((*source)->info().spacing, (std::array<double, 3>{0.75, 0.75, 1.5}));
          EXPECT_TRUE(ReadsVolume(source->get(), native));
        }
      }
    }
  }
}

TEST(MetaImageSourceTest, HeaderSizeSkipsBytesAndMinusOneMeansDataAtTheEnd) {
  auto fs = NewMemoryFileSystem();
  const std::string native = testing::MakeSamples(ScalarType::kUint16, kDims);
  testing::WriteFile(fs.get(), "h/skip.mhd",
                     Header(ScalarType::kUint16, "HeaderSize = 21\nElementDataFile = a.dat\n"));
  testing::WriteFile(fs.get(), "h/a.dat", std::string(21, 'x') + native);
  testing::WriteFile(
      fs.get(), "h/zskip.mhd",
      Header(ScalarType::kUint16, "CompressedData = True\nHeaderSize = 9\nElementDataFile = z.dat\n"));
  testing::WriteFile(fs.get(), "h/z.dat", std::string(9, 'x') + testing::ZlibCompress(native));
  testing::WriteFile(fs.get(), "h/end.mhd",
                     Header(ScalarType::kUint16, "HeaderSize = -1\nElementDataFile = e.dat\n"));
  testing::WriteFile(fs.get(), "h/e.dat", std::string(333, 'x') + native);
  testing::WriteFile(
      fs.get(), "h/end.mha",
      Header(ScalarType::kUint16, "HeaderSize = -1\nElementDataFile = LOCAL\n") + "junk" + native);
  for (const char* path : {"h/skip.mhd", "h/zskip.mhd", "h/end.mhd", "h/end.mha"}) {
    SCOPED_TRACE(path);
    auto source = Open(fs.get(), path);
    ASSERT_TRUE(source.ok()) << source.status().message();
    EXPECT_TRUE(ReadsVolume(source->get(), native));
  }
}

TEST(MetaImageSourceTest, MalformedOrMissingFieldsNameTheFieldAndLine) {
  auto fs = NewMemoryFileSystem();
  testing::WriteFile(fs.get(), "x.mhd",
                     "NDims = 3\nElementType = MET_UCHAR\nDimSize = 4 4\nElementDataFile = x.raw\n");
  auto source = Open(fs.get(), "x.mhd");
  ASSERT_FALSE(source.ok());
  EXPECT_EQ(source.status().message(), "x.mhd:3: field 'DimSize': expected 3 integers");

  const std::pair<std::string, std::vector<std::string>> cases[] = {
      {"NDims = 3\nElementType = MET_UCHAR\nElementDataFile = x.raw\n",
       {"x.mhd:3:", "field 'DimSize'", "missing"}},
      {"NDims = 3\nDimSize = 4 4 4\nElementDataFile = x.raw\n",
       {"x.mhd:3:", "field 'ElementType'", "missing"}},
      {"DimSize = 4 4 4\nElementType = MET_UCHAR\nElementDataFile = x.raw\n", {"field 'NDims'", "missing"}},
      {"NDims = 3\nDimSize = 4 4 4\nElementType = MET_UCHAR\n",
       {"x.mhd:3:", "field 'ElementDataFile'", "missing"}},
      {"NDims = three\n", {"x.mhd:1:", "field 'NDims'"}},
      {"NDims = 3\nElementSpacing = 1 -1 1\n", {"x.mhd:2:", "field 'ElementSpacing'"}},
      {"NDims = 3\nCompressedData = maybe\n", {"x.mhd:2:", "field 'CompressedData'", "True or False"}},
      {"NDims = 3\nBinaryDataByteOrderMSB = yes\n", {"x.mhd:2:", "field 'BinaryDataByteOrderMSB'"}},
      {"NDims = 3\nDimSize = 4 1 4\nElementType = MET_UCHAR\nElementDataFile = x.raw\n",
       {"x.mhd:2:", "4x1x4"}},
      {"NDims = 3\nDimSize = 4 4 4\nElementType = MET_UCHAR\nCompressedData = True\nHeaderSize = -1\n"
       "ElementDataFile = x.raw\n",
       {"x.mhd:5:", "field 'HeaderSize'", "uncompressed"}},
      {"NDims = 3\nthis line has no equals sign\n", {"x.mhd:2:", "Key = Value"}},
  };
  for (const auto& [text, words] : cases) {
    testing::WriteFile(fs.get(), "x.mhd", text);
    EXPECT_TRUE(FailsWith(Open(fs.get(), "x.mhd").status(), words)) << text;
  }
}

TEST(MetaImageSourceTest, UnsupportedValuesAreNamed) {
  auto fs = NewMemoryFileSystem();
  const std::pair<std::string, std::string> cases[] = {
      {"NDims = 3\nDimSize = 4 4 4\nElementType = MET_DOUBLE\nElementDataFile = LOCAL\n",
       "ElementType 'MET_DOUBLE'"},
      {"NDims = 2\nDimSize = 4 4\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n", "NDims 2"},
      {"NDims = 3\nElementNumberOfChannels = 3\nElementDataFile = LOCAL\n", "ElementNumberOfChannels '3'"},
      {"ObjectType = Mesh\n", "ObjectType 'Mesh'"},
      {"BinaryData = False\n", "BinaryData 'False'"},
      {"NDims = 3\nElementDataFile = slice%03d.raw 1 10 1\n", "multi-file"},
  };
  for (const auto& [text, words] : cases) {
    testing::WriteFile(fs.get(), "u.mha", text + std::string(64, '\0'));
    const Status status = Open(fs.get(), "u.mha").status();
    EXPECT_TRUE(FailsWith(status, {"u.mha:", words})) << text;
    EXPECT_EQ(status.code(), Status::Code::kUnsupported) << text;
  }
}

TEST(MetaImageSourceTest, PlacesTheVolumeAsItkReadsTransformMatrixAndOffset) {
  auto fs = NewMemoryFileSystem();
  const std::string samples = testing::MakeSamples(ScalarType::kUint8, kDims);
  // Axis x points along −y, y along +x (a rotation about z), z along +z; spacings 0.75 0.75 1.5.
  testing::WriteFile(fs.get(), "w/r.mha",
                     "ObjectType = Image\nNDims = 3\nDimSize = 5 7 8\nElementType = MET_UCHAR\n"
                     "TransformMatrix = 0 -1 0 1 0 0 0 0 1\nOffset = 10 -20 30.5\n"
                     "ElementSpacing = 0.75 0.75 1.5\nElementDataFile = LOCAL\n" + samples);
  auto rotated = Open(fs.get(), "w/r.mha");
  ASSERT_TRUE(rotated.ok()) << rotated.status().message();
  const VolumeInfo& info = (*rotated)->info();
  ASSERT_TRUE(info.world.has_value());
  EXPECT_EQ(info.world->space, "LPS");
  EXPECT_EQ(info.world->voxel_to_world,
            (std::array<double, 12>{0, 0.75, 0, 10, -0.75, 0, 0, -20, 0, 0, 1.5, 30.5}));

  // ITK's aliases, a mirrored axis, and Offset alone (the axes stay the grid's).
  testing::WriteFile(fs.get(), "w/m.mha",
                     "ObjectType = Image\nNDims = 3\nDimSize = 5 7 8\nElementType = MET_UCHAR\n"
                     "Orientation = -1 0 0 0 1 0 0 0 1\nPosition = 1 2 3\nElementDataFile = LOCAL\n" + samples);
  auto mirrored = Open(fs.get(), "w/m.mha");
  ASSERT_TRUE(mirrored.ok()) << mirrored.status().message();
  EXPECT_EQ((*mirrored)->info().world->voxel_to_world, (std::array<double, 12>{-1, 0, 0, 1, 0, 1, 0, 2, 0, 0, 1, 3}));
  testing::WriteFile(fs.get(), "w/o.mha", Header(ScalarType::kUint8, "ElementDataFile = LOCAL\n") + samples);
  auto offset_only = Open(fs.get(), "w/o.mha");
  ASSERT_TRUE(offset_only.ok()) << offset_only.status().message();
  EXPECT_EQ((*offset_only)->info().world->voxel_to_world,
            (std::array<double, 12>{0.75, 0, 0, 0, 0, 0.75, 0, 0, 0, 0, 1.5, 0}));

  testing::WriteFile(fs.get(), "w/n.mha",
                     "ObjectType = Image\nNDims = 3\nDimSize = 5 7 8\nElementType = MET_UCHAR\n"
                     "ElementDataFile = LOCAL\n" + samples);
  auto unplaced = Open(fs.get(), "w/n.mha");
  ASSERT_TRUE(unplaced.ok()) << unplaced.status().message();
  EXPECT_FALSE((*unplaced)->info().world.has_value()) << "no Offset or TransformMatrix places nothing";

  for (const std::string bad : {"TransformMatrix = 1 0 0\n", "Offset = 0 nan 0\n", "Rotation = 1 0 0 0 1 0 0 0 x\n"}) {
    testing::WriteFile(fs.get(), "w/bad.mha", Header(ScalarType::kUint8, bad + "ElementDataFile = LOCAL\n") + samples);
    EXPECT_TRUE(FailsWith(Open(fs.get(), "w/bad.mha").status(), {"w/bad.mha:", "finite numbers"})) << bad;
  }
}

TEST(MetaImageSourceTest, ShortDataAndTruncatedZlibNameTheFile) {
  auto fs = NewMemoryFileSystem();
  testing::WriteFile(fs.get(), "s/a.mhd", Header(ScalarType::kInt16, "ElementDataFile = a.raw\n"));
  testing::WriteFile(fs.get(), "s/a.raw", std::string(500, '\0'));
  EXPECT_TRUE(FailsWith(Open(fs.get(), "s/a.mhd").status(), {"s/a.raw", "size 500 bytes", "at least 560"}));

  testing::WriteFile(fs.get(), "s/e.mhd",
                     Header(ScalarType::kInt16, "HeaderSize = -1\nElementDataFile = e.raw\n"));
  testing::WriteFile(fs.get(), "s/e.raw", std::string(500, '\0'));
  EXPECT_TRUE(FailsWith(Open(fs.get(), "s/e.mhd").status(), {"s/e.raw", "size 500 bytes", "at least 560"}));

  const std::string native = testing::MakeSamples(ScalarType::kInt16, kDims);
  const std::string packed = testing::ZlibCompress(native);
  testing::WriteFile(fs.get(), "s/t.mha",
                     Header(ScalarType::kInt16, "CompressedData = True\nElementDataFile = LOCAL\n") +
                         packed.substr(0, packed.size() / 2));
  auto source = Open(fs.get(), "s/t.mha");
  ASSERT_TRUE(source.ok()) << source.status().message();
  std::string all(native.size(), '\0');
  EXPECT_TRUE(FailsWith((*source)->ReadSlices(0, kDims.z, all.data()), {"s/t.mha", "zlib"}));
}

}  // namespace
}  // namespace voxstore
