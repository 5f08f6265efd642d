// The brick file of a time step (storage/store/brick_format.h), opened as OpenTimeStep opens it and
// read whole, record by record and with every checksum verified. Its header, footer and chunk
// table checksums (storage/store) are verified in the fuzz build too, so the fuzzer gets past them
// only by keeping them intact.
#include <algorithm>

#include "storage/store/brick_file_reader.h"
#include "tests/fuzz/fuzz_support.h"

namespace voxstore::fuzz {
namespace {

void FuzzOne(std::string_view input) {
  std::unique_ptr<FileSystem> fs = FileSystemWith("bricks", input);
  auto reader = BrickFileReader::Open(fs.get(), "bricks");
  if (!reader.ok()) return;
  const BrickFileReader& r = **reader;
  if (r.record_bytes() == 0) return;
  const uint64_t count = std::min<uint64_t>(r.record_count(), kMaxDecodedBytes / r.record_bytes());
  (void)r.ReadRecords(0, count, [](const char*, size_t) { return Status::Ok(); });
  (void)r.VerifyAll();
}

}  // namespace
}  // namespace voxstore::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  voxstore::fuzz::FuzzOne(voxstore::fuzz::AsText(data, size));
  return 0;
}
