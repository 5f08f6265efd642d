// Real volumes (../shared/data): the mesh from the store equals the brute-force marching cubes
// over the whole volume, at isovalues across each volume's range.
#include <gtest/gtest.h>

#include <filesystem>

#include "index/step/time_step_ingest.h"
#include "query/isosurface_query.h"
#include "tests/query/mesh_checks.h"
#include "tests/query/reference_marching_cubes.h"
#include "tests/support/memory_volume_source.h"
#include "tests/support/test_support.h"

namespace voxstore::query {
namespace {

template <typename T>
void ExpectStoreMatchesBruteForce(const std::string& path, const std::vector<double>& isos) {
  SCOPED_TRACE(path);
  auto source = OpenVolumeSource(DefaultFileSystem(), SourceSpec{.path = path});
  ASSERT_TRUE(source.ok()) << source.status().message();
  const VolumeInfo info = (*source)->info();
  testing::Volume<T> volume{info.dims, std::vector<T>(static_cast<size_t>(info.dims.Voxels()))};
  ASSERT_TRUE((*source)->ReadSlices(0, info.dims.z, volume.values.data()).ok());

  auto fs = NewMemoryFileSystem();
  auto memory = voxstore::testing::MemoryVolumeSource::FromSamples(info, volume.values);
  IngestOptions options;
  auto ingested = index::IngestTimeStep(fs.get(), "/store", 0, &memory, options, nullptr);
  ASSERT_TRUE(ingested.ok()) << ingested.status().message();
  auto catalog = Catalog::Open(fs.get(), "/store");
  ASSERT_TRUE(catalog.ok());
  auto step = index::OpenTimeStep(fs.get(), *catalog, 0);
  ASSERT_TRUE(step.ok());
  for (double iso : isos) {
    MemoryMeshSink sink;
    QueryStats stats;
    ASSERT_TRUE(RunIsosurfaceQuery(*step, iso, {}, &sink, &stats).ok());
    const Mesh expected = testing::ReferenceMarchingCubes(volume, iso);
    EXPECT_GT(expected.triangle_count(), 0u) << "iso " << iso;
    EXPECT_TRUE(testing::SameMesh(expected, sink.mesh())) << "iso " << iso;
  }
}

TEST(SharedDataQueryTest, StoreMeshesEqualBruteForceOnRealVolumes) {
  const auto root = voxstore::testing::SharedDataDir();
  if (!root) GTEST_SKIP() << "shared data folder not found (set VOXSTORE_SHARED_DATA)";
  const std::string dir = *root;
  ExpectStoreMatchesBruteForce<uint8_t>(dir + "/nucleon/nucleon_41x41x41_uint8.raw.zst", {20, 100, 180});
  ExpectStoreMatchesBruteForce<uint8_t>(dir + "/neghip/neghip_64x64x64_uint8.raw.zst", {30, 64, 128});
  ExpectStoreMatchesBruteForce<uint8_t>(dir + "/head_mr_small/head_mr_48x62x42_uint8.raw.zst", {40, 90});
  ExpectStoreMatchesBruteForce<uint16_t>(dir + "/walnut_ct/walnut_128x96x114_uint16.raw.zst", {1000, 3000});
}

}  // namespace
}  // namespace voxstore::query
