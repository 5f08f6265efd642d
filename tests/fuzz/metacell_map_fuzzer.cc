// The metacell map of a time step (index/spatial/metacell_map.h), opened as a step's renderer and
// box read-back open it, for the seed store's grid (17³ uint8, m = 8), then asked for every
// metacell's range, record and sub-block ranges.
#include "index/spatial/metacell_map.h"
#include "tests/fuzz/fuzz_support.h"

namespace voxstore::fuzz {
namespace {

void FuzzOne(std::string_view input) {
  std::unique_ptr<FileSystem> fs = FileSystemWith(index::kMetacellMapFileName, input);
  const MetacellGrid grid(Dims{17, 17, 17}, 8);
  auto map = index::MetacellMap::Open(fs.get(), index::kMetacellMapFileName, grid, ScalarType::kUint8);
  if (!map.ok()) return;
  const int sub_blocks = index::SubBlockCount(8);
  for (uint32_t id = 0; id < grid.total(); ++id) {
    (void)(*map)->range(id);
    (void)(*map)->RecordOf(id);
    for (int i = 0; i < sub_blocks; ++i) (void)(*map)->SubBlockRange(id, i);
  }
}

}  // namespace
}  // namespace voxstore::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  voxstore::fuzz::FuzzOne(voxstore::fuzz::AsText(data, size));
  return 0;
}
