// The histogram file of a time step (docs/store_format.md, "Histogram file"), read as
// Step::Histogram reads it (ReadBlobFile, then DecodeStepHistogram) for a 17³ store, then every
// bin's sample range looked up as `info --histogram` shows it. The input is the blob's payload:
// WriteBlobFile wraps it, so that the blob's checksum does not stop the fuzzer before the parser.
#include "index/step/step_histogram.h"
#include "storage/store/blob_file.h"
#include "tests/fuzz/fuzz_support.h"

namespace voxstore::fuzz {
namespace {

void FuzzOne(std::string_view input) {
  std::unique_ptr<FileSystem> fs = NewMemoryFileSystem();
  const std::string path = index::kHistogramFileName;
  if (!WriteBlobFile(fs.get(), path, index::kHistogramBlobKind, input).ok()) return;
  auto bytes = ReadBlobFile(fs.get(), path, index::kHistogramBlobKind);
  if (!bytes.ok()) return;
  auto h = index::DecodeStepHistogram(*bytes, 17 * 17 * 17, path);
  if (!h.ok()) return;
  size_t bins = index::HistogramBin(*h, h->min) + index::HistogramBin(*h, h->max);
  for (size_t i = 0; i < h->counts.size(); ++i) bins += index::HistogramBin(*h, h->bin_lo + static_cast<double>(i) * h->bin_width);
  (void)bins;
}

}  // namespace
}  // namespace voxstore::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  voxstore::fuzz::FuzzOne(voxstore::fuzz::AsText(data, size));
  return 0;
}
