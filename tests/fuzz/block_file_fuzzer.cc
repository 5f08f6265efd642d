// The block file of a legacy step's block directory (storage/blocks/block_format.h), opened as
// OpenBlockDirectory opens it for the renderer, then every block read (at most kMaxDecodedBytes).
#include <algorithm>
#include <vector>

#include "storage/blocks/block_file_reader.h"
#include "storage/blocks/block_format.h"
#include "tests/fuzz/fuzz_support.h"

namespace voxstore::fuzz {
namespace {

void FuzzOne(std::string_view input) {
  const std::string path = BlockFileName(8);
  std::unique_ptr<FileSystem> fs = FileSystemWith(path, input);
  auto reader = BlockFileReader::Open(fs.get(), path);
  if (!reader.ok()) return;
  const BlockFileReader& r = **reader;
  if (r.PayloadBytes() == 0 || r.PayloadBytes() > static_cast<size_t>(kMaxDecodedBytes)) return;
  std::vector<char> block(r.PayloadBytes());
  const uint64_t blocks = std::min<uint64_t>(r.grid().total(), kMaxDecodedBytes / r.PayloadBytes());
  for (uint32_t id = 0; id < blocks; ++id) (void)r.ReadBlock(id, block.data());
}

}  // namespace
}  // namespace voxstore::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  voxstore::fuzz::FuzzOne(voxstore::fuzz::AsText(data, size));
  return 0;
}
