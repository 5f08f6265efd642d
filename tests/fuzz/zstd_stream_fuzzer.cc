// A zstd stream (storage/sources/zstd_decoder.cc) as the data of a compressed raw volume,
// "name_9x9x9_uint8.raw.zst", opened and read as `voxstore ingest` does.
#include "tests/fuzz/volume_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  voxstore::fuzz::OpenAndReadVolume("input_9x9x9_uint8.raw.zst", voxstore::fuzz::AsText(data, size));
  return 0;
}
