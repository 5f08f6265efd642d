// HDF5 datasets written by h5py (write_hdf5.py) read back through OpenVolumeSource.
#include "storage/sources/hdf5_source.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "tests/storage/sources/python_writer.h"
#include "tests/storage/sources/source_test_util.h"
#include "tests/support/test_support.h"

namespace voxstore {
namespace {

using testing::FailsWith;
using testing::ReadsVolume;

const Dims kDims{7, 5, 6};  // x, y, z: the dataset's shape is (6, 5, 7)

std::string NumpyType(ScalarType type) {
  return type == ScalarType::kFloat32 ? "float32" : std::string(ScalarTypeName(type));
}

::testing::AssertionResult WriteHdf5(const testing::ScratchDir& dir, const std::string& native,
                                     const std::string& out, const std::string& args) {
  testing::WriteFile(DefaultFileSystem(), dir.File("in.raw"), native);
  return testing::RunPythonWriter(
      "write_hdf5.py", testing::ShellQuote(dir.File("in.raw")) + " " + testing::ShellQuote(out) + " " + args);
}

Result<std::unique_ptr<VolumeSource>> OpenDataset(const std::string& path, const std::string& dataset,
                                                  int64_t volume = 0, int time_axis = 0) {
  SourceSpec spec;
  spec.path = path;
  spec.dataset = dataset;
  spec.volume = volume;
  spec.time_axis = time_axis;
  return OpenVolumeSource(DefaultFileSystem(), spec);
}

TEST(Hdf5SourceTest, ReadsH5pyDatasetsInEveryTypeLayoutAndByteOrder) {
  VOXSTORE_REQUIRE_PYTHON_MODULE("h5py", "python3-h5py");
  testing::ScratchDir dir;
  const std::string layouts[] = {"", "--chunks 2,3,4", "--chunks 4,5,7 --gzip"};
  for (ScalarType type : testing::kAllTypes) {
    for (const std::string& layout : layouts) {
      for (bool big : {false, true}) {
        SCOPED_TRACE(std::string(ScalarTypeName(type)) + " " + layout + (big ? " big-endian" : ""));
        const std::string native = testing::MakeSamples(type, kDims, 3);
        const std::string out = dir.File("v.h5");
        ASSERT_TRUE(WriteHdf5(dir, native, out,
                              "--shape 6,5,7 --dtype " + NumpyType(type) + " --dataset /scan/density " +
                                  layout + (big ? " --big-endian" : "")));
        auto source = OpenDataset(out, "/scan/density");
        ASSERT_TRUE(source.ok()) << source.status().message();
        EXPECT_EQ((*source)->info().dims, kDims);
        EXPECT_EQ((*source)->info().type, type);
        EXPECT_EQ((*source)->Describe(), "hdf5 " + out + " /scan/density");
        EXPECT_TRUE(ReadsVolume(source->get(), native));
      }
    }
  }
}

TEST(Hdf5SourceTest, ReadsChunkedGzipDatasetsInThinSlabs) {
  VOXSTORE_REQUIRE_PYTHON_MODULE("h5py", "python3-h5py");
  testing::ScratchDir dir;
  const Dims dims{40, 33, 50};
  const std::string native = testing::MakeSamples(ScalarType::kUint16, dims, 4);
  ASSERT_TRUE(WriteHdf5(dir, native, dir.File("big.h5"),
                        "--shape 50,33,40 --dtype uint16 --dataset /v --chunks 16,16,16 --gzip"));
  auto source = OpenDataset(dir.File("big.h5"), "/v");
  ASSERT_TRUE(source.ok()) << source.status().message();
  EXPECT_EQ((*source)->info().dims, dims);
  EXPECT_TRUE(ReadsVolume(source->get(), native));
  // One layer of chunks (16 deep, 3 × 3 of 16² × 2 B) is what the source holds and reports.
  EXPECT_EQ((*source)->MemoryBytes(), 9u * 16 * 16 * 16 * 2);

  // Capped below a layer: the source holds no more than the cap, and still reads every sample.
  auto capped = OpenHdf5Source(dir.File("big.h5"), "/v", 0, 0, /*cache_cap=*/20000);
  ASSERT_TRUE(capped.ok()) << capped.status().message();
  EXPECT_EQ((*capped)->MemoryBytes(), 20000u);
  EXPECT_TRUE(ReadsVolume(capped->get(), native));
}

// Interleaves per-step volumes into a 4-D C-order array whose axis `time_axis` is time.
std::string Interleave(const std::vector<std::string>& steps, const Dims& d, int time_axis) {
  const size_t elem = steps[0].size() / static_cast<size_t>(d.Voxels());
  const int64_t t_count = static_cast<int64_t>(steps.size());
  std::string out(steps[0].size() * steps.size(), '\0');
  for (int64_t t = 0; t < t_count; ++t) {
    for (int64_t v = 0; v < d.Voxels(); ++v) {
      // v = (z * ny + y) * nx + x; the 4-D index puts t at position time_axis among (z, y, x).
      const int64_t x = v % d.x, y = v / d.x % d.y, z = v / d.x / d.y;
      const int64_t zyx[3] = {z, y, x}, extent[3] = {d.z, d.y, d.x};
      int64_t index = 0;
      for (int axis = 0, s = 0; axis < 4; ++axis) {
        if (axis == time_axis) {
          index = index * t_count + t;
        } else {
          index = index * extent[s] + zyx[s];
          ++s;
        }
      }
      std::copy_n(steps[static_cast<size_t>(t)].data() + v * static_cast<int64_t>(elem), elem,
                  out.data() + index * static_cast<int64_t>(elem));
    }
  }
  return out;
}

TEST(Hdf5SourceTest, Reads4DDatasetsAsTimeSeriesAlongTheTimeAxis) {
  VOXSTORE_REQUIRE_PYTHON_MODULE("h5py", "python3-h5py");
  testing::ScratchDir dir;
  std::vector<std::string> steps;
  for (int t = 0; t < 3; ++t) steps.push_back(testing::MakeSamples(ScalarType::kFloat32, kDims, 20 + t));
  for (int time_axis : {0, 3, 1}) {
    for (const std::string layout : {"", " --chunks 2,2,3,3 --gzip"}) {
      SCOPED_TRACE("time axis " + std::to_string(time_axis) + layout);
      std::string shape;
      const std::string zyx[3] = {"6", "5", "7"};
      for (int axis = 0, s = 0; axis < 4; ++axis) {
        if (axis > 0) shape += ',';
        shape += axis == time_axis ? std::string("3") : zyx[s++];
      }
      const std::string out = dir.File("t.h5");
      ASSERT_TRUE(WriteHdf5(dir, Interleave(steps, kDims, time_axis), out,
                            "--shape " + shape + " --dtype float32 --dataset /series" + layout));
      for (int t = 2; t >= 0; --t) {
        auto source = OpenDataset(out, "/series", t, time_axis);
        ASSERT_TRUE(source.ok()) << source.status().message();
        EXPECT_EQ((*source)->info().dims, kDims);
        EXPECT_TRUE(ReadsVolume(source->get(), steps[static_cast<size_t>(t)])) << "t=" << t;
      }
      EXPECT_TRUE(FailsWith(OpenDataset(out, "/series", 3, time_axis).status(),
                            {out, "/series", "volume 3 out of range", "3 volumes"}));
    }
  }
}

TEST(Hdf5SourceTest, AMissingOrWrongDatasetListsTheDatasetsOfTheFile) {
  VOXSTORE_REQUIRE_PYTHON_MODULE("h5py", "python3-h5py");
  testing::ScratchDir dir;
  const std::string out = dir.File("two.h5");
  ASSERT_TRUE(WriteHdf5(dir, testing::MakeSamples(ScalarType::kUint8, kDims), out,
                        "--shape 6,5,7 --dtype uint8 --dataset /grp/vol --also /other"));
  const std::vector<std::string> listing = {out, "/grp/vol (6x5x7 uint8)", "/other (2x3 float64)"};
  std::vector<std::string> missing = listing;
  missing.push_back("--dataset is required");
  EXPECT_TRUE(FailsWith(OpenDataset(out, "").status(), missing));
  std::vector<std::string> wrong = listing;
  wrong.push_back("/grp/nothing: no such dataset");
  EXPECT_TRUE(FailsWith(OpenDataset(out, "/grp/nothing").status(), wrong));
  EXPECT_TRUE(FailsWith(OpenDataset(out, "/grp").status(), {"/grp: no such dataset", "/grp/vol"}));
  EXPECT_TRUE(FailsWith(OpenDataset(out, "/other").status(), {out, "/other", "rank 2", "not supported"}));
}

TEST(Hdf5SourceTest, MalformedFilesFailInOneLineNamingTheFile) {
  VOXSTORE_REQUIRE_PYTHON_MODULE("h5py", "python3-h5py");
  testing::ScratchDir dir;
  FileSystem* fs = DefaultFileSystem();
  EXPECT_TRUE(FailsWith(OpenDataset(dir.File("none.h5"), "/v").status(), {"none.h5", "no such file"}));

  ASSERT_TRUE(WriteHdf5(dir, testing::MakeSamples(ScalarType::kFloat32, Dims{7, 5, 12}), dir.File("f64.h5"),
                        "--shape 6,5,7 --dtype float64 --dataset /v"));
  EXPECT_TRUE(
      FailsWith(OpenDataset(dir.File("f64.h5"), "/v").status(), {"f64.h5", "float64", "not supported"}));
  ASSERT_TRUE(WriteHdf5(dir, testing::MakeSamples(ScalarType::kFloat32, kDims), dir.File("i32.h5"),
                        "--shape 6,5,7 --dtype int32 --dataset /v"));
  EXPECT_TRUE(
      FailsWith(OpenDataset(dir.File("i32.h5"), "/v").status(), {"i32.h5", "int32", "not supported"}));
  ASSERT_TRUE(WriteHdf5(dir, testing::MakeSamples(ScalarType::kUint8, kDims), dir.File("thin.h5"),
                        "--shape 1,35,6 --dtype uint8 --dataset /v"));
  EXPECT_FALSE(OpenDataset(dir.File("thin.h5"), "/v").ok());
  ASSERT_TRUE(WriteHdf5(dir, testing::MakeSamples(ScalarType::kUint8, kDims), dir.File("t.h5"),
                        "--shape 6,5,7,1 --dtype uint8 --dataset /v"));
  EXPECT_TRUE(FailsWith(OpenDataset(dir.File("t.h5"), "/v", 0, 4).status(), {"t.h5", "--time-axis 4"}));

  testing::WriteFile(fs, dir.File("junk.h5"), std::string(4096, 'x'));
  EXPECT_TRUE(
      FailsWith(OpenDataset(dir.File("junk.h5"), "/v").status(), {"junk.h5", "expected an HDF5 file"}));

  // Truncated: the chunks at the end of the file are missing.
  const Dims dims{32, 32, 32};
  ASSERT_TRUE(WriteHdf5(dir, testing::MakeSamples(ScalarType::kUint16, dims), dir.File("full.h5"),
                        "--shape 32,32,32 --dtype uint16 --dataset /v --chunks 8,32,32"));
  std::ifstream in(dir.File("full.h5"), std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  testing::WriteFile(fs, dir.File("cut.h5"), bytes.str().substr(0, bytes.str().size() / 2));
  auto cut = OpenDataset(dir.File("cut.h5"), "/v");
  if (cut.ok()) {
    std::string buffer(static_cast<size_t>((*cut)->info().TotalBytes()), '\0');
    EXPECT_TRUE(FailsWith((*cut)->ReadSlices(0, dims.z, buffer.data()), {"cut.h5", "/v", "failed"}));
  } else {
    EXPECT_TRUE(FailsWith(cut.status(), {"cut.h5"}));
  }
}

}  // namespace
}  // namespace voxstore
