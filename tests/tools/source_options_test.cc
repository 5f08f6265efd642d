// The input options of ingest/render (tools/source_options.cc): --volume, --dataset and --time-axis
// reach the SourceSpec, and `voxstore ingest` reads a 4-D HDF5 dataset written by h5py.
#include "tools/source_options.h"

#include <gtest/gtest.h>

#include <sstream>

#include "voxstore/volume_source.h"
#include "tests/storage/sources/python_writer.h"
#include "tests/storage/sources/source_test_util.h"
#include "tests/support/test_support.h"
#include "tools/command.h"

namespace voxstore {
namespace {

TEST(SourceOptionsTest, PassesVolumeDatasetAndTimeAxisToTheSpec) {
  tools::SourceArgs args;
  args.input = "f.h5";
  args.dataset = "/scan/density";
  args.volume = 3;
  args.time_axis = 2;
  auto spec = tools::MakeSourceSpec(args);
  ASSERT_TRUE(spec.ok()) << spec.status().message();
  EXPECT_EQ(spec->dataset, "/scan/density");
  EXPECT_EQ(spec->volume, 3);
  EXPECT_EQ(spec->time_axis, 2);
  args.volume = -1;
  EXPECT_TRUE(
      testing::FailsWith(tools::MakeSourceSpec(args).status(), {"--volume -1", "expected 0 or more"}));
}

TEST(SourceOptionsTest, IngestReadsAVolumeOfA4DHdf5DatasetAndListsDatasetsWhenNoneIsNamed) {
  if (!VOXSTORE_HAVE_HDF5) GTEST_SKIP() << "built without HDF5 (libhdf5-dev)";
  VOXSTORE_REQUIRE_PYTHON_MODULE("h5py", "python3-h5py");
  testing::ScratchDir dir;
  const Dims dims{17, 12, 10};
  std::string steps;
  for (int t = 0; t < 2; ++t) steps += testing::MakeSamples(ScalarType::kUint8, dims, 30 + t);
  testing::WriteFile(DefaultFileSystem(), dir.File("in.raw"), steps);
  const std::string h5 = dir.File("t.h5");
  ASSERT_TRUE(testing::RunPythonWriter(
      "write_hdf5.py", testing::ShellQuote(dir.File("in.raw")) + " " + testing::ShellQuote(h5) +
                           " --shape 2,10,12,17 --dtype uint8 --dataset /series"));
  std::ostringstream out, err;
  tools::CommandContext ctx{DefaultFileSystem(), out, err};
  const std::string store = dir.File("store");
  ASSERT_EQ(tools::RunVoxstore({"ingest", "--input", h5, "--dataset", "/series", "--volume", "1",
                                "--time-axis", "0", "--store", store, "--timestep", "1"},
                               ctx),
            0)
      << err.str();
  EXPECT_NE(out.str().find("hdf5 " + h5 + " /series volume 1 of 2"), std::string::npos) << out.str();

  EXPECT_NE(tools::RunVoxstore({"ingest", "--input", h5, "--store", store}, ctx), 0);
  EXPECT_NE(err.str().find("--dataset is required; the file holds /series (2x10x12x17 uint8)"),
            std::string::npos)
      << err.str();
}

}  // namespace
}  // namespace voxstore
