// The spatial index file of a legacy step's block directory (index/spatial/spatial_index_file.h),
// opened as OpenPagedVolume opens it beside the seed's block file (17³ uint8, blocks of 8³), then
// every block's octree read.
#include "index/spatial/spatial_index_file.h"
#include "tests/fuzz/fuzz_support.h"

namespace voxstore::fuzz {
namespace {

void FuzzOne(std::string_view input) {
  const std::string path = index::SpatialIndexFileName(8);
  std::unique_ptr<FileSystem> fs = FileSystemWith(path, input);
  const BlockGrid grid(Dims{17, 17, 17}, 8);
  auto file = index::SpatialIndexFile::Open(fs.get(), path, grid, ScalarType::kUint8);
  if (!file.ok()) return;
  for (uint32_t id = 0; id < grid.total(); ++id) (void)(*file)->ReadOctree(id);
}

}  // namespace
}  // namespace voxstore::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  voxstore::fuzz::FuzzOne(voxstore::fuzz::AsText(data, size));
  return 0;
}
