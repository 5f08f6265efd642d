// The gradient-ranges file of a time step (docs/store_format.md, "Gradient ranges file"), read as
// OpenStepMetacells reads it (ReadBlobFile, then DecodeGradientRanges) for a 17³ grid of 8³
// metacells, then every range used as the DVR path's block discrimination would. The input is the
// blob's payload: WriteBlobFile wraps it, so that the blob's checksum does not stop the fuzzer.
#include "index/step/gradient_ranges.h"
#include "storage/store/blob_file.h"
#include "tests/fuzz/fuzz_support.h"

namespace voxstore::fuzz {
namespace {

void FuzzOne(std::string_view input) {
  std::unique_ptr<FileSystem> fs = NewMemoryFileSystem();
  const std::string path = index::kGradientRangesFileName;
  if (!WriteBlobFile(fs.get(), path, index::kGradientRangesBlobKind, input).ok()) return;
  auto bytes = ReadBlobFile(fs.get(), path, index::kGradientRangesBlobKind);
  if (!bytes.ok()) return;
  auto ranges = index::DecodeGradientRanges(*bytes, 8, path);
  if (!ranges.ok()) return;
  index::ValueRange all;
  for (const index::ValueRange& r : *ranges) all.Extend(r);
  (void)all;
}

}  // namespace
}  // namespace voxstore::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  voxstore::fuzz::FuzzOne(voxstore::fuzz::AsText(data, size));
  return 0;
}
