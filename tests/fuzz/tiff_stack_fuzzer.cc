// A TIFF or BigTIFF page stack (storage/sources/tiff_source.cc over libtiff's client I/O): the page
// scan at open (sizes, sample types, directory offsets) and every page's strips or tiles, through
// OpenVolumeSource as `voxstore ingest` opens "input.tif".
#include "tests/fuzz/volume_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  voxstore::fuzz::OpenAndReadVolume("input.tif", voxstore::fuzz::AsText(data, size));
  return 0;
}
