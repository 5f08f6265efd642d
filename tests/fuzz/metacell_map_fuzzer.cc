// The metacell map of a time step (index/spatial/metacell_map.h), opened as a step's renderer and
// box read-back open it, for the seed store's grid (17³ uint8, m = 8), then asked for every
// metacell's range, record and sub-block ranges.
#include "index/spatial/metacell_map.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace voxstore;
  std::unique_ptr<FileSystem> fs = fuzz::FileSystemWith(index::kMetacellMapFileName, fuzz::AsText(data, size));
  const MetacellGrid grid(Dims{17, 17, 17}, 8);
  auto map = index::MetacellMap::Open(fs.get(), index::kMetacellMapFileName, grid, ScalarType::kUint8);
  if (!map.ok()) return 0;
  const int sub_blocks = index::SubBlockCount(8);
  for (uint32_t id = 0; id < grid.total(); ++id) {
    (void)(*map)->range(id);
    (void)(*map)->RecordOf(id);
    for (int i = 0; i < sub_blocks; ++i) (void)(*map)->SubBlockRange(id, i);
  }
  return 0;
}
