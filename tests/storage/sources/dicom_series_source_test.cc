// DICOM series written by pydicom (write_dicom.py) read back through OpenVolumeSource.
#include "storage/sources/dicom_series_source.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "tests/storage/sources/python_writer.h"
#include "tests/storage/sources/source_test_util.h"
#include "tests/support/test_support.h"

namespace voxstore {
namespace {

using testing::FailsWith;
using testing::ReadsVolume;

const Dims kDims{9, 7, 6};

::testing::AssertionResult WriteSeries(const testing::ScratchDir& scratch, const std::string& native,
                                       const std::string& dir, const std::string& args) {
  testing::WriteFile(DefaultFileSystem(), scratch.File("in.raw"), native);
  return testing::RunPythonWriter("write_dicom.py", testing::ShellQuote(scratch.File("in.raw")) + " " +
                                                        testing::ShellQuote(dir) + " " + "--dims 9,7,6 " +
                                                        args);
}

Result<std::unique_ptr<VolumeSource>> OpenSeries(const std::string& dir, const std::string& series = "") {
  SourceSpec spec;
  spec.path = dir;
  spec.series = series;
  return OpenVolumeSource(DefaultFileSystem(), spec);
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// `native` uint16 samples mapped by v - 1024 into int16.
std::string MinusOffset(const std::string& native) {
  std::string out(native.size(), '\0');
  for (size_t i = 0; i < native.size() / 2; ++i) {
    uint16_t v;
    std::memcpy(&v, native.data() + 2 * i, 2);
    const int16_t w = static_cast<int16_t>(static_cast<int>(v) - 1024);
    std::memcpy(out.data() + 2 * i, &w, 2);
  }
  return out;
}

// uint16 samples below 4096 (BitsStored 12), like a CT scanner's.
std::string TwelveBitSamples(uint64_t seed) {
  std::string s = testing::MakeSamples(ScalarType::kUint16, kDims, seed);
  for (size_t i = 0; i < s.size() / 2; ++i) {
    uint16_t v;
    std::memcpy(&v, s.data() + 2 * i, 2);
    v &= 0x0fff;
    std::memcpy(s.data() + 2 * i, &v, 2);
  }
  return s;
}

TEST(DicomSeriesSourceTest, OrdersShuffledFilesByPositionAndAppliesTheRescale) {
  VOXSTORE_REQUIRE_PYTHON_MODULE("pydicom", "python3-pydicom");
  testing::ScratchDir scratch;
  const std::string native = TwelveBitSamples(1);
  // Axial, and oblique (rotated about x by 30 degrees): the order is along the normal either way.
  for (const std::string orientation : {"1,0,0,0,1,0", "1,0,0,0,0.8660254037844387,0.5"}) {
    SCOPED_TRACE(orientation);
    const std::string dir = scratch.File("ct" + std::to_string(orientation.size()));
    ASSERT_TRUE(
        WriteSeries(scratch, native, dir,
                    "--dtype uint16 --series 1.2.826.0.1.1 --spacing 0.7,0.6,2.5 --slope 1 --inter -1024 "
                    "--bits-stored 12 --orientation " +
                        orientation));
    testing::WriteFile(DefaultFileSystem(), dir + "/README.txt", "not a DICOM file\n");
    auto source = OpenSeries(dir);
    ASSERT_TRUE(source.ok()) << source.status().message();
    EXPECT_EQ((*source)->info().dims, kDims);
    EXPECT_EQ((*source)->info().type, ScalarType::kInt16);  // [0, 4095] - 1024 fits
    const auto& spacing = (*source)->info().spacing;
    EXPECT_DOUBLE_EQ(spacing[0], 0.7);
    EXPECT_DOUBLE_EQ(spacing[1], 0.6);
    EXPECT_NEAR(spacing[2], 2.5, 1e-9);
    EXPECT_TRUE(ReadsVolume(source->get(), MinusOffset(native)));
  }
}

TEST(DicomSeriesSourceTest, ReadsUnscaledAndFractionallyScaledSeries) {
  VOXSTORE_REQUIRE_PYTHON_MODULE("pydicom", "python3-pydicom");
  testing::ScratchDir scratch;
  for (ScalarType type : {ScalarType::kUint8, ScalarType::kInt16, ScalarType::kUint16}) {
    SCOPED_TRACE(std::string(ScalarTypeName(type)));
    const std::string native = testing::MakeSamples(type, kDims, 2);
    const std::string dir = scratch.File(std::string(ScalarTypeName(type)));
    ASSERT_TRUE(WriteSeries(scratch, native, dir,
                            "--dtype " + std::string(ScalarTypeName(type)) + " --series 1.2.3"));
    auto source = OpenSeries(dir);
    ASSERT_TRUE(source.ok()) << source.status().message();
    EXPECT_EQ((*source)->info().type, type);
    EXPECT_TRUE(ReadsVolume(source->get(), native));
  }
  const std::string native = testing::MakeSamples(ScalarType::kInt16, kDims, 3);
  ASSERT_TRUE(WriteSeries(scratch, native, scratch.File("pet"),
                          "--dtype int16 --series 1.2.4 --slope 0.5 --inter 3"));
  auto source = OpenSeries(scratch.File("pet"));
  ASSERT_TRUE(source.ok()) << source.status().message();
  ASSERT_EQ((*source)->info().type, ScalarType::kFloat32);
  std::string got(static_cast<size_t>((*source)->info().TotalBytes()), '\0');
  ASSERT_TRUE((*source)->ReadSlices(0, kDims.z, got.data()).ok());
  for (size_t i = 0; i < static_cast<size_t>(kDims.Voxels()); ++i) {
    int16_t v;
    float f;
    std::memcpy(&v, native.data() + 2 * i, 2);
    std::memcpy(&f, got.data() + 4 * i, 4);
    ASSERT_EQ(f, static_cast<float>(0.5 * v + 3)) << "voxel " << i;
  }
}

TEST(DicomSeriesSourceTest, DecodesACompressedTransferSyntax) {
  VOXSTORE_REQUIRE_PYTHON_MODULE("pydicom", "python3-pydicom");
  testing::ScratchDir scratch;
  // RLE Lossless, encoded by pydicom and decoded by GDCM: the same samples as the uncompressed series.
  for (ScalarType type : {ScalarType::kUint8, ScalarType::kInt16, ScalarType::kUint16}) {
    SCOPED_TRACE(std::string(ScalarTypeName(type)));
    const std::string native = testing::MakeSamples(type, kDims, 5);
    const std::string dir = scratch.File(std::string("rle_") + std::string(ScalarTypeName(type)));
    ASSERT_TRUE(WriteSeries(scratch, native, dir,
                            "--dtype " + std::string(ScalarTypeName(type)) + " --series 1.2.5 --rle"));
    auto source = OpenSeries(dir);
    ASSERT_TRUE(source.ok()) << source.status().message();
    EXPECT_EQ((*source)->info().dims, kDims);
    EXPECT_TRUE(ReadsVolume(source->get(), native));
  }
}

TEST(DicomSeriesSourceTest, ReadsTheSeriesADicomdirLists) {
  VOXSTORE_REQUIRE_PYTHON_MODULE("pydicom", "python3-pydicom");
  testing::ScratchDir scratch;
  const std::string native = testing::MakeSamples(ScalarType::kInt16, kDims, 6);
  // pydicom's FileSet puts the files in subfolders (PT000000/ST000000/SE000000/IM…) under the DICOMDIR.
  const std::string dir = scratch.File("media");
  ASSERT_TRUE(WriteSeries(scratch, native, dir, "--dtype int16 --series 1.2.6 --dicomdir"));
  auto source = OpenVolumeSource(DefaultFileSystem(), SourceSpec{.path = dir + "/DICOMDIR"});
  ASSERT_TRUE(source.ok()) << source.status().message();
  EXPECT_EQ((*source)->info().dims, kDims);
  EXPECT_TRUE(ReadsVolume(source->get(), native));

  // The folder holding the DICOMDIR reads through it (its slices are in subfolders); a DICOMDIR
  // that is not one is a one-line error.
  auto folder = OpenSeries(dir);
  ASSERT_TRUE(folder.ok()) << folder.status().message();
  EXPECT_TRUE(ReadsVolume(folder->get(), native));
  const std::string fake = scratch.File("fake");
  ASSERT_TRUE(DefaultFileSystem()->CreateDirs(fake).ok());
  testing::WriteFile(DefaultFileSystem(), fake + "/DICOMDIR", "not a DICOM file\n");
  const Status status = OpenVolumeSource(DefaultFileSystem(), SourceSpec{.path = fake + "/DICOMDIR"}).status();
  EXPECT_TRUE(FailsWith(status, {fake + "/DICOMDIR", "DICOMDIR"})) << status.message();
}

TEST(DicomSeriesSourceTest, SeveralSeriesInOneFolderAreListedAndOneIsPickedByUid) {
  VOXSTORE_REQUIRE_PYTHON_MODULE("pydicom", "python3-pydicom");
  testing::ScratchDir scratch;
  const std::string dir = scratch.File("two");
  const std::string a = testing::MakeSamples(ScalarType::kUint16, kDims, 4);
  const std::string b = testing::MakeSamples(ScalarType::kUint16, kDims, 5);
  ASSERT_TRUE(WriteSeries(scratch, a, dir, "--dtype uint16 --series 1.2.840.10.1 --prefix A"));
  ASSERT_TRUE(WriteSeries(scratch, b, dir, "--dtype uint16 --series 1.2.840.10.2 --prefix B"));
  EXPECT_TRUE(FailsWith(OpenSeries(dir).status(),
                        {dir, "2 series", "--series", "1.2.840.10.1 (6 files)", "1.2.840.10.2 (6 files)"}));
  auto second = OpenSeries(dir, "1.2.840.10.2");
  ASSERT_TRUE(second.ok()) << second.status().message();
  EXPECT_TRUE(ReadsVolume(second->get(), b));
  EXPECT_TRUE(FailsWith(OpenSeries(dir, "9.9").status(), {dir, "no series 9.9", "1.2.840.10.1"}));
}

TEST(DicomSeriesSourceTest, MalformedSeriesFailInOneLineNamingTheFolderOrFile) {
  VOXSTORE_REQUIRE_PYTHON_MODULE("pydicom", "python3-pydicom");
  testing::ScratchDir scratch;
  const std::string native = testing::MakeSamples(ScalarType::kUint16, kDims, 6);
  ASSERT_TRUE(WriteSeries(scratch, native, scratch.File("gap"), "--dtype uint16 --series 1.5 --skip 3"));
  EXPECT_TRUE(
      FailsWith(OpenSeries(scratch.File("gap")).status(), {"gap", "apart along the slice normal", "evenly"}));
  ASSERT_TRUE(WriteSeries(scratch, native, scratch.File("odd"), "--dtype uint16 --series 1.6 --odd-size 2"));
  EXPECT_TRUE(FailsWith(OpenSeries(scratch.File("odd")).status(), {"odd/", "8x7", "expected 9x7"}));
  testing::WriteFile(DefaultFileSystem(), scratch.File("none/a.txt"), "text");
  EXPECT_TRUE(
      FailsWith(OpenSeries(scratch.File("none")).status(), {"none", "no DICOM files", "slice pattern"}));
  ASSERT_TRUE(WriteSeries(scratch, native, scratch.File("cut"), "--dtype uint16 --series 1.7"));
  // Cut one file's pixel data short: found when that slice is read.
  auto source = OpenSeries(scratch.File("cut"));
  ASSERT_TRUE(source.ok()) << source.status().message();
  const std::string victim = scratch.File("cut/IM0003");
  std::string bytes = ReadAll(victim);
  testing::WriteFile(DefaultFileSystem(), victim, bytes.substr(0, bytes.size() - 40));
  std::string buffer(static_cast<size_t>((*source)->info().TotalBytes()), '\0');
  EXPECT_TRUE(FailsWith((*source)->ReadSlices(0, kDims.z, buffer.data()), {"IM0003"}));
}

}  // namespace
}  // namespace voxstore
