// MetaImage (.mha, header and data in one file: ElementDataFile = LOCAL): the header parser and the
// data section behind it, through OpenVolumeSource as `voxstore ingest` opens a volume.
#include "tests/fuzz/volume_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  voxstore::fuzz::OpenAndReadVolume("input.mha", voxstore::fuzz::AsText(data, size));
  return 0;
}
