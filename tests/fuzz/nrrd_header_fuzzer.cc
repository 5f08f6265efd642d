// NRRD (.nrrd, header and data in one file): the header parser and the data section behind it
// (raw, gzip or zstd encoded), through OpenVolumeSource as `voxstore ingest` opens a volume.
#include "tests/fuzz/volume_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  voxstore::fuzz::OpenAndReadVolume("input.nrrd", voxstore::fuzz::AsText(data, size));
  return 0;
}
