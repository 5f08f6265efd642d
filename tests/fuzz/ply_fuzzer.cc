// PLY meshes (query/ply_reader.cc), read with ReadPly as `voxstore demo` reads the meshes it checks.
#include "query/ply_reader.h"
#include "tests/fuzz/fuzz_support.h"

namespace voxstore::fuzz {
namespace {

void FuzzOne(std::string_view input) {
  std::unique_ptr<FileSystem> fs = FileSystemWith("mesh.ply", input);
  (void)query::ReadPly(fs.get(), "mesh.ply");
}

}  // namespace
}  // namespace voxstore::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  voxstore::fuzz::FuzzOne(voxstore::fuzz::AsText(data, size));
  return 0;
}
