// NIfTI volumes written by nibabel (write_nifti.py) read back through OpenVolumeSource.
#include "storage/sources/nifti_source.h"

#include <gtest/gtest.h>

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

const Dims kDims{7, 5, 6};

std::string NumpyType(ScalarType type) {
  return type == ScalarType::kFloat32 ? "float32" : std::string(ScalarTypeName(type));
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Writes `native` (little-endian on this machine) as RAW and has nibabel turn it into `out`.
::testing::AssertionResult WriteNifti(const testing::ScratchDir& dir, const std::string& native,
                                      const std::string& out, const std::string& args) {
  testing::WriteFile(DefaultFileSystem(), dir.File("in.raw"), native);
  return testing::RunPythonWriter("write_nifti.py", testing::ShellQuote(dir.File("in.raw")) + " " +
                                                        testing::ShellQuote(out) + " " + args);
}

Result<std::unique_ptr<VolumeSource>> OpenVolume(const std::string& path, int64_t volume = 0) {
  SourceSpec spec;
  spec.path = path;
  spec.volume = volume;
  return OpenVolumeSource(DefaultFileSystem(), spec);
}

TEST(NiftiSourceTest, ReadsNibabelFilesInEveryTypeVersionAndForm) {
  VOXSTORE_REQUIRE_PYTHON_MODULE("nibabel", "python3-nibabel");
  testing::ScratchDir dir;
  for (ScalarType type : testing::kAllTypes) {
    for (int version : {1, 2}) {
      for (const std::string name : {"v.nii", "v.nii.gz", "v.hdr"}) {
        // Big-endian on alternate cases: every type, version and form is covered in each order.
        for (bool big : {(version + name.size() + static_cast<size_t>(type)) % 2 == 0}) {
          SCOPED_TRACE(std::string(ScalarTypeName(type)) + " NIfTI-" + std::to_string(version) + " " + name +
                       (big ? " big-endian" : ""));
          const std::string native = testing::MakeSamples(type, kDims, version);
          const std::string out = dir.File(std::to_string(version) + name);
          ASSERT_TRUE(WriteNifti(dir, native, out,
                                 "--dims 7,5,6 --dtype " + NumpyType(type) + " --version " +
                                     std::to_string(version) + " --zooms 0.5,1.25,3" +
                                     (big ? " --big-endian" : "")));
          auto source = OpenVolume(out);
          ASSERT_TRUE(source.ok()) << source.status().message();
          EXPECT_EQ((*source)->info().dims, kDims);
          EXPECT_EQ((*source)->info().type, type);
          EXPECT_EQ((*source)->info().spacing, (std::array<double, 3>{0.5, 1.25, 3.0}));
          EXPECT_NE((*source)->Describe().find("nifti"), std::string::npos) << (*source)->Describe();
          EXPECT_TRUE(ReadsVolume(source->get(), native));
        }
      }
    }
  }
}

TEST(NiftiSourceTest, ReadsEachVolumeOfA4DFileAsATimeStep) {
  VOXSTORE_REQUIRE_PYTHON_MODULE("nibabel", "python3-nibabel");
  testing::ScratchDir dir;
  constexpr int kSteps = 3;
  std::string all;
  for (int t = 0; t < kSteps; ++t) all += testing::MakeSamples(ScalarType::kUint16, kDims, 10 + t);
  for (const std::string name : {"t.nii", "t.nii.gz"}) {
    for (int version : {1, 2}) {
      SCOPED_TRACE(name + " NIfTI-" + std::to_string(version));
      const std::string out = dir.File(std::to_string(version) + name);
      ASSERT_TRUE(
          WriteNifti(dir, all, out, "--dims 7,5,6,3 --dtype uint16 --version " + std::to_string(version)));
      for (int t = kSteps - 1; t >= 0; --t) {
        auto source = OpenVolume(out, t);
        ASSERT_TRUE(source.ok()) << source.status().message();
        EXPECT_EQ((*source)->info().dims, kDims);
        const size_t bytes = static_cast<size_t>(kDims.Voxels()) * 2;
        EXPECT_TRUE(ReadsVolume(source->get(), all.substr(static_cast<size_t>(t) * bytes, bytes)))
            << "t=" << t;
      }
      EXPECT_TRUE(FailsWith(OpenVolume(out, kSteps).status(), {out, "volume 3 out of range", "3 volumes"}));
    }
  }
}

// Compares a source's samples with the values nibabel reports (float32, scaling applied).
void ExpectValues(VolumeSource* source, const std::string& expected_f32) {
  const VolumeInfo& info = source->info();
  std::string got(static_cast<size_t>(info.TotalBytes()), '\0');
  ASSERT_TRUE(source->ReadSlices(0, info.dims.z, got.data()).ok());
  ASSERT_EQ(expected_f32.size(), static_cast<size_t>(info.dims.Voxels()) * 4);
  for (size_t i = 0; i < static_cast<size_t>(info.dims.Voxels()); ++i) {
    float want;
    std::memcpy(&want, expected_f32.data() + 4 * i, 4);
    if (info.type == ScalarType::kInt16) {
      int16_t v;
      std::memcpy(&v, got.data() + 2 * i, 2);
      ASSERT_EQ(v, want) << "voxel " << i;
    } else if (info.type == ScalarType::kUint16) {
      uint16_t v;
      std::memcpy(&v, got.data() + 2 * i, 2);
      ASSERT_EQ(v, want) << "voxel " << i;
    } else {
      float v;
      std::memcpy(&v, got.data() + 4 * i, 4);
      ASSERT_EQ(v, want) << "voxel " << i;
    }
  }
}

TEST(NiftiSourceTest, AppliesSlopeAndInterceptInTheTypeTheyNeed) {
  VOXSTORE_REQUIRE_PYTHON_MODULE("nibabel", "python3-nibabel");
  struct Case {
    ScalarType stored;
    double slope, inter;
    ScalarType expected;
  };
  const Case cases[] = {
      {ScalarType::kUint8, 2, -100, ScalarType::kInt16},     // [-100, 410] fits int16
      {ScalarType::kInt16, 1, -1024, ScalarType::kFloat32},  // [-33792, 31743] does not
      {ScalarType::kUint8, 200, 1000, ScalarType::kUint16},  // [1000, 52000] fits uint16, not int16
      {ScalarType::kUint16, 1, 1, ScalarType::kFloat32},     // [1, 65536] fits neither
      {ScalarType::kUint16, 0.25, 3, ScalarType::kFloat32},  // fractional slope
      {ScalarType::kFloat32, 2, 0.5, ScalarType::kFloat32},
      {ScalarType::kInt16, -1, 0, ScalarType::kFloat32},  // -(-32768) does not fit
  };
  testing::ScratchDir dir;
  for (const Case& c : cases) {
    for (const std::string name : {"s.nii", "s.nii.gz"}) {
      SCOPED_TRACE(std::string(ScalarTypeName(c.stored)) + " slope " + std::to_string(c.slope) + " inter " +
                   std::to_string(c.inter) + " " + name);
      const std::string out = dir.File(name);
      ASSERT_TRUE(WriteNifti(dir, testing::MakeSamples(c.stored, kDims), out,
                             "--dims 7,5,6 --dtype " + NumpyType(c.stored) + " --slope " +
                                 std::to_string(c.slope) + " --inter " + std::to_string(c.inter) +
                                 " --expected " + testing::ShellQuote(dir.File("e.f32"))));
      auto source = OpenVolume(out);
      ASSERT_TRUE(source.ok()) << source.status().message();
      EXPECT_EQ((*source)->info().type, c.expected);
      ExpectValues(source->get(), ReadAll(dir.File("e.f32")));
    }
  }
}

TEST(NiftiSourceTest, UnscaledFilesKeepTheirType) {
  VOXSTORE_REQUIRE_PYTHON_MODULE("nibabel", "python3-nibabel");
  testing::ScratchDir dir;
  const std::string native = testing::MakeSamples(ScalarType::kInt16, kDims);
  ASSERT_TRUE(WriteNifti(dir, native, dir.File("u.nii"), "--dims 7,5,6 --dtype int16 --slope 1 --inter 0"));
  auto source = OpenVolume(dir.File("u.nii"));
  ASSERT_TRUE(source.ok()) << source.status().message();
  EXPECT_EQ((*source)->info().type, ScalarType::kInt16);
  EXPECT_TRUE(ReadsVolume(source->get(), native));
}

TEST(NiftiSourceTest, MalformedFilesFailInOneLineNamingTheFile) {
  VOXSTORE_REQUIRE_PYTHON_MODULE("nibabel", "python3-nibabel");
  testing::ScratchDir dir;
  FileSystem* fs = DefaultFileSystem();
  const std::string native = testing::MakeSamples(ScalarType::kUint8, kDims);

  // Truncated data: the header promises more samples than the file holds.
  ASSERT_TRUE(WriteNifti(dir, native, dir.File("full.nii"), "--dims 7,5,6 --dtype uint8"));
  const std::string full = ReadAll(dir.File("full.nii"));
  testing::WriteFile(fs, dir.File("cut.nii"), full.substr(0, full.size() - 10));
  EXPECT_TRUE(
      FailsWith(OpenVolume(dir.File("cut.nii")).status(), {dir.File("cut.nii"), "expected at least"}));

  // Truncated gzip: fails when the missing slices are read.
  ASSERT_TRUE(WriteNifti(dir, native, dir.File("full.nii.gz"), "--dims 7,5,6 --dtype uint8"));
  const std::string gz = ReadAll(dir.File("full.nii.gz"));
  testing::WriteFile(fs, dir.File("cut.nii.gz"), gz.substr(0, gz.size() / 2));
  auto cut = OpenVolume(dir.File("cut.nii.gz"));
  if (cut.ok()) {
    std::string buffer(static_cast<size_t>((*cut)->info().TotalBytes()), '\0');
    EXPECT_TRUE(FailsWith((*cut)->ReadSlices(0, kDims.z, buffer.data()), {"cut.nii.gz"}));
  }

  // A truncated header, and bytes that are not a header at all.
  testing::WriteFile(fs, dir.File("short.nii"), full.substr(0, 100));
  EXPECT_TRUE(
      FailsWith(OpenVolume(dir.File("short.nii")).status(), {dir.File("short.nii"), "expected a NIfTI"}));
  testing::WriteFile(fs, dir.File("junk.nii"), std::string(1000, 'x'));
  EXPECT_TRUE(
      FailsWith(OpenVolume(dir.File("junk.nii")).status(), {dir.File("junk.nii"), "expected a NIfTI"}));

  // Unsupported sample type and shapes.
  ASSERT_TRUE(WriteNifti(dir, testing::MakeSamples(ScalarType::kFloat32, Dims{7, 5, 12}), dir.File("f64.nii"),
                         "--dims 7,5,6 --dtype float64"));
  EXPECT_TRUE(
      FailsWith(OpenVolume(dir.File("f64.nii")).status(), {dir.File("f64.nii"), "FLOAT64", "not supported"}));
  ASSERT_TRUE(WriteNifti(dir, native.substr(0, 35), dir.File("flat.nii"), "--dims 7,5 --dtype uint8"));
  EXPECT_TRUE(
      FailsWith(OpenVolume(dir.File("flat.nii")).status(), {dir.File("flat.nii"), "2-D", "not supported"}));
  ASSERT_TRUE(WriteNifti(dir, native.substr(0, 7 * 5), dir.File("thin.nii"), "--dims 7,5,1 --dtype uint8"));
  EXPECT_FALSE(OpenVolume(dir.File("thin.nii")).ok());

  // A pair whose image file is missing.
  ASSERT_TRUE(WriteNifti(dir, native, dir.File("pair.hdr"), "--dims 7,5,6 --dtype uint8"));
  ASSERT_EQ(std::remove(dir.File("pair.img").c_str()), 0);
  EXPECT_TRUE(FailsWith(OpenVolume(dir.File("pair.hdr")).status(), {"pair."}));
}

}  // namespace
}  // namespace voxstore
