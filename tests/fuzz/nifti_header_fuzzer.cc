// A NIfTI-1/NIfTI-2 file (storage/sources/nifti_source.cc over libnifti2, then the samples through
// data_stream.cc, and rescaled_source.cc when scl_slope/scl_inter apply), through OpenVolumeSource
// as `voxstore ingest` opens it. libnifti2 opens files by path, so unlike the other targets this one
// writes its input to a real file in a temporary directory (removed at exit): "input.nii", or
// "input.nii.gz" when the input starts like gzip.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>

#include "tests/fuzz/volume_file.h"

namespace {

// Made on first use; a char array, so that it outlives the exit handler that removes it.
const char* ScratchDir() {
  static char name[] = "/tmp/nifti_header_fuzzer.XXXXXX";
  static const bool made = [] {
    if (mkdtemp(name) == nullptr) __builtin_trap();
    std::atexit([] { rmdir(name); });
    return true;
  }();
  (void)made;
  return name;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace voxstore;
  const bool gzip = size >= 2 && data[0] == 0x1f && data[1] == 0x8b;
  const std::string path = JoinPath(ScratchDir(), gzip ? "input.nii.gz" : "input.nii");
  if (!fuzz::WriteFile(DefaultFileSystem(), path, fuzz::AsText(data, size))) __builtin_trap();
  fuzz::OpenAndReadVolume(DefaultFileSystem(), path);
  std::remove(path.c_str());
  return 0;
}
