// The index blob of a time step: the compact interval tree's format (index/README.md, version 1 and
// 2), read as OpenTimeStep reads it (ReadBlobFile, then CompactIntervalTree::Deserialize), then
// queried at every value of the type as `voxstore query` would. The input is the blob's payload:
// WriteBlobFile wraps it, so that the blob's own checksum (storage/store, verified in every
// build) does not stop the fuzzer before the tree's parser. The store's type is uint8.
#include <vector>

#include "index/compact_interval_tree.h"
#include "index/step/time_step_ingest.h"
#include "storage/store/blob_file.h"
#include "tests/fuzz/fuzz_support.h"

namespace voxstore::fuzz {
namespace {

void FuzzOne(std::string_view input) {
  std::unique_ptr<FileSystem> fs = NewMemoryFileSystem();
  if (!WriteBlobFile(fs.get(), index::kIndexFileName, index::kIndexBlobKind, input).ok()) return;
  auto bytes = ReadBlobFile(fs.get(), index::kIndexFileName, index::kIndexBlobKind);
  if (!bytes.ok()) return;
  auto tree = index::CompactIntervalTree::Deserialize(*bytes, ScalarType::kUint8, index::kIndexFileName);
  if (!tree.ok()) return;
  std::vector<index::BrickRange> ranges;
  for (int lambda = 0; lambda <= 256; ++lambda) tree->Query(lambda, &ranges);
  (void)tree->stats();
}

}  // namespace
}  // namespace voxstore::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  voxstore::fuzz::FuzzOne(voxstore::fuzz::AsText(data, size));
  return 0;
}
