// TIFF stacks written by tifffile (write_tiff.py) read back through OpenVolumeSource.
#include "storage/sources/tiff_source.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "tests/storage/sources/python_writer.h"
#include "tests/storage/sources/source_test_util.h"
#include "tests/support/test_support.h"

namespace voxstore {
namespace {

using testing::FailsWith;
using testing::ReadsVolume;

const Dims kDims{37, 21, 6};  // not multiples of the 16x16 tiles

std::string NumpyType(ScalarType type) {
  return type == ScalarType::kFloat32 ? "float32" : std::string(ScalarTypeName(type));
}

::testing::AssertionResult WriteTiff(const testing::ScratchDir& dir, const std::string& native,
                                     const std::string& out, const std::string& args) {
  testing::WriteFile(DefaultFileSystem(), dir.File("in.raw"), native);
  return testing::RunPythonWriter(
      "write_tiff.py", testing::ShellQuote(dir.File("in.raw")) + " " + testing::ShellQuote(out) + " " + args);
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(TiffSourceTest, ReadsTifffileStacksInEveryTypeAndLayout) {
  VOXSTORE_REQUIRE_PYTHON_MODULE("tifffile", "python3-tifffile");
  testing::ScratchDir dir;
  const std::string layouts[] = {"", "--bigtiff", "--compression zlib", "--tile 16,16",
                                 "--bigtiff --tile 16,32 --compression zlib"};
  for (ScalarType type : testing::kAllTypes) {
    for (const std::string& layout : layouts) {
      for (bool big : {false, true}) {
        SCOPED_TRACE(std::string(ScalarTypeName(type)) + " " + layout + (big ? " big-endian" : ""));
        const std::string native = testing::MakeSamples(type, kDims, 5);
        const std::string out = dir.File("s.tif");
        ASSERT_TRUE(WriteTiff(
            dir, native, out,
            "--dims 37,21,6 --dtype " + NumpyType(type) + " " + layout + (big ? " --big-endian" : "")));
        auto source = testing::Open(DefaultFileSystem(), out);
        ASSERT_TRUE(source.ok()) << source.status().message();
        EXPECT_EQ((*source)->info().dims, kDims);
        EXPECT_EQ((*source)->info().type, type);
        EXPECT_EQ((*source)->Describe(), "tiff " + out);
        EXPECT_TRUE(ReadsVolume(source->get(), native));
      }
    }
  }
}

TEST(TiffSourceTest, ReadsThroughTheFileSystemSoTheInMemoryOneWorks) {
  VOXSTORE_REQUIRE_PYTHON_MODULE("tifffile", "python3-tifffile");
  testing::ScratchDir dir;
  const std::string native = testing::MakeSamples(ScalarType::kUint16, kDims, 6);
  ASSERT_TRUE(WriteTiff(dir, native, dir.File("s.tiff"), "--dims 37,21,6 --dtype uint16 --compression zlib"));
  auto fs = NewMemoryFileSystem();
  testing::WriteFile(fs.get(), "m/s.tiff", ReadAll(dir.File("s.tiff")));
  auto source = testing::Open(fs.get(), "m/s.tiff");
  ASSERT_TRUE(source.ok()) << source.status().message();
  EXPECT_TRUE(ReadsVolume(source->get(), native));
}

// A directory of one-page TIFF files (--slices): slices in the order of the files' numbers, not of
// their names; strips and tiles, 8/16-bit and float.
TEST(TiffSourceTest, ReadsADirectoryOfTifffileSlicesInNumberOrder) {
  VOXSTORE_REQUIRE_PYTHON_MODULE("tifffile", "python3-tifffile");
  testing::ScratchDir dir;
  const std::string numbers = "3,9,10,27,100,101";  // "100" sorts before "27" and "3" by name
  for (ScalarType type : {ScalarType::kUint8, ScalarType::kUint16, ScalarType::kInt16, ScalarType::kFloat32}) {
    for (const std::string layout : {"", "--tile 16,16 --compression zlib", "--bigtiff"}) {
      SCOPED_TRACE(std::string(ScalarTypeName(type)) + " " + layout);
      const std::string slices = dir.File(std::string("slices_") + std::string(ScalarTypeName(type)) +
                                          (layout.empty() ? "" : layout.substr(2, 4)));
      ASSERT_TRUE(DefaultFileSystem()->CreateDirs(slices).ok());
      const std::string native = testing::MakeSamples(type, kDims, 7);
      ASSERT_TRUE(WriteTiff(dir, native, slices,
                            "--dims 37,21,6 --dtype " + NumpyType(type) + " " + layout +
                                " --slices img_%d.tif --numbers " + numbers));
      SourceSpec spec;
      spec.path = slices;
      spec.slice_pattern = "img_%d.tif";
      auto source = OpenVolumeSource(DefaultFileSystem(), spec);
      ASSERT_TRUE(source.ok()) << source.status().message();
      EXPECT_EQ((*source)->info().dims, kDims);
      EXPECT_EQ((*source)->info().type, type);
      EXPECT_EQ((*source)->Describe(), "tiff slices " + slices + "/img_%d.tif (6 files)");
      EXPECT_TRUE(ReadsVolume(source->get(), native));
    }
  }
  // A slice of another size or type is named, with the page inside it.
  const std::string mixed = dir.File("mixed");
  ASSERT_TRUE(DefaultFileSystem()->CreateDirs(mixed).ok());
  ASSERT_TRUE(WriteTiff(dir, testing::MakeSamples(ScalarType::kUint8, kDims), mixed,
                        "--dims 37,21,6 --dtype uint8 --slices s%02d.tif --numbers 0,1,2,3,4,5"));
  ASSERT_TRUE(WriteTiff(dir, testing::MakeSamples(ScalarType::kUint16, Dims{37, 21, 1}), mixed,
                        "--dims 37,21,1 --dtype uint16 --slices s%02d.tif --numbers 3"));
  SourceSpec spec;
  spec.path = mixed;
  spec.slice_pattern = "s%02d.tif";
  EXPECT_TRUE(FailsWith(OpenVolumeSource(DefaultFileSystem(), spec).status(),
                        {mixed + "/s03.tif: page 0: 37x21 uint16, expected 37x21 uint8 like page 0 of the first file"}));
  spec.slice_pattern = "t%02d.tif";
  EXPECT_TRUE(FailsWith(OpenVolumeSource(DefaultFileSystem(), spec).status(),
                        {mixed + ": no file matches the slice pattern 't%02d.tif'"}));
}

TEST(TiffSourceTest, MalformedFilesFailInOneLineNamingTheFile) {
  VOXSTORE_REQUIRE_PYTHON_MODULE("tifffile", "python3-tifffile");
  testing::ScratchDir dir;
  auto fs = NewMemoryFileSystem();
  testing::WriteFile(fs.get(), "junk.tif", std::string(1000, 'x'));
  EXPECT_TRUE(FailsWith(testing::Open(fs.get(), "junk.tif").status(), {"junk.tif", "expected a TIFF"}));

  const std::string native = testing::MakeSamples(ScalarType::kUint8, kDims);
  ASSERT_TRUE(WriteTiff(dir, native, dir.File("rgb.tif"), "--dims 37,21,6 --dtype uint8 --rgb"));
  EXPECT_TRUE(FailsWith(testing::Open(DefaultFileSystem(), dir.File("rgb.tif")).status(),
                        {"rgb.tif", "page 0", "3 samples per pixel", "not supported"}));
  ASSERT_TRUE(WriteTiff(dir, testing::MakeSamples(ScalarType::kFloat32, Dims{37, 21, 12}),
                        dir.File("f64.tif"), "--dims 37,21,6 --dtype float64"));
  EXPECT_TRUE(FailsWith(testing::Open(DefaultFileSystem(), dir.File("f64.tif")).status(),
                        {"f64.tif", "64-bit float", "not supported"}));
  ASSERT_TRUE(WriteTiff(dir, native.substr(0, 37 * 21), dir.File("one.tif"), "--dims 37,21,1 --dtype uint8"));
  EXPECT_TRUE(FailsWith(testing::Open(DefaultFileSystem(), dir.File("one.tif")).status(), {"one.tif"}));

  // Truncated: the last pages' data (or directories) are missing.
  ASSERT_TRUE(WriteTiff(dir, native, dir.File("full.tif"), "--dims 37,21,6 --dtype uint8"));
  const std::string full = ReadAll(dir.File("full.tif"));
  testing::WriteFile(fs.get(), "cut.tif", full.substr(0, full.size() * 2 / 3));
  auto cut = testing::Open(fs.get(), "cut.tif");
  if (cut.ok()) {
    std::string buffer(static_cast<size_t>((*cut)->info().TotalBytes()), '\0');
    EXPECT_TRUE(FailsWith((*cut)->ReadSlices(0, (*cut)->info().dims.z, buffer.data()), {"cut.tif", "page"}));
  } else {
    EXPECT_TRUE(FailsWith(cut.status(), {"cut.tif"}));
  }
}

}  // namespace
}  // namespace voxstore
