// PLY meshes (query/ply_reader.cc), read with ReadPly as `voxstore demo` reads the meshes it checks.
#include "query/ply_reader.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace voxstore;
  std::unique_ptr<FileSystem> fs = fuzz::FileSystemWith("mesh.ply", fuzz::AsText(data, size));
  (void)query::ReadPly(fs.get(), "mesh.ply");
  return 0;
}
