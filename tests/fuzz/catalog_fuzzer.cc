// catalog.json and partitions.json: the input is the store's catalog.json, '\0', its partitions.json,
// '\0', and the catalog.json written into every partition it lists. Opened as `voxstore query` opens
// a store (OpenPartitionedStore, then each partition's catalog and each step's check).
#include <algorithm>

#include "index/step/partitioned_reader.h"
#include "tests/fuzz/fuzz_support.h"

namespace voxstore::fuzz {
namespace {

void FuzzOne(std::string_view input) {
  const auto files = SplitAtNul(input, 3);
  std::unique_ptr<FileSystem> fs = FileSystemWith(JoinPath("store", kCatalogFileName), files[0]);
  if (files.size() > 1) WriteFile(fs.get(), JoinPath("store", index::kPartitionLayoutFileName), files[1]);
  auto store = index::OpenPartitionedStore(fs.get(), "store");
  if (!store.ok()) return;
  (void)DescribeTimesteps(store->catalog.timesteps());
  // A handful of partitions is enough to reach every path; the count itself is the catalog's.
  for (int r = 0; r < std::min(store->partitions(), 4); ++r) {
    if (files.size() > 2 && store->partitions() > 1) {
      WriteFile(fs.get(), JoinPath(store->layout.PartitionPath(r), kCatalogFileName), files[2]);
    }
    auto part = index::OpenPartitionCatalog(fs.get(), *store, r);
    if (!part.ok()) continue;
    for (int64_t t : store->catalog.timesteps()) (void)index::CheckPartitionStep(*store, r, *part, t);
  }
}

}  // namespace
}  // namespace voxstore::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  voxstore::fuzz::FuzzOne(voxstore::fuzz::AsText(data, size));
  return 0;
}
