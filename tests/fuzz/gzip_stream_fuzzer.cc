// A gzip stream (Boost.iostreams' inflater, storage/sources/inflate_decoder.cc) as the data of a
// compressed raw volume, "name_9x9x9_uint8.raw.gz", opened and read as `voxstore ingest` does. The
// zlib codec is reached through the MetaImage target (CompressedData = True).
#include "tests/fuzz/volume_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  voxstore::fuzz::OpenAndReadVolume("input_9x9x9_uint8.raw.gz", voxstore::fuzz::AsText(data, size));
  return 0;
}
