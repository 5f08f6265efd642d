// The spatial index file of a legacy step's block directory (index/spatial/spatial_index_file.h),
// opened as OpenPagedVolume opens it beside the seed's block file (17³ uint8, blocks of 8³), then
// every block's octree read.
#include "index/spatial/spatial_index_file.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace voxstore;
  const std::string path = index::SpatialIndexFileName(8);
  std::unique_ptr<FileSystem> fs = fuzz::FileSystemWith(path, fuzz::AsText(data, size));
  const BlockGrid grid(Dims{17, 17, 17}, 8);
  auto file = index::SpatialIndexFile::Open(fs.get(), path, grid, ScalarType::kUint8);
  if (!file.ok()) return 0;
  for (uint32_t id = 0; id < grid.total(); ++id) (void)(*file)->ReadOctree(id);
  return 0;
}
