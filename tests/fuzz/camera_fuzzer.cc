// Camera JSON (render/camera.cc), read as `voxstore render --camera FILE` reads it, and checked
// with ValidateCamera; a valid camera is written back and parsed again (CameraToJson round trip).
#include "render/camera.h"
#include "tests/fuzz/fuzz_support.h"

namespace voxstore::fuzz {
namespace {

void FuzzOne(std::string_view input) {
  std::unique_ptr<FileSystem> fs = FileSystemWith("camera.json", input);
  auto text = ReadFileToString(fs.get(), "camera.json");
  if (!text.ok()) return;
  auto camera = ParseCameraJson(*text, "camera.json");
  if (!camera.ok() || !ValidateCamera(*camera, "camera.json").ok()) return;
  if (!ParseCameraJson(CameraToJson(*camera), "round trip").ok()) __builtin_trap();
}

}  // namespace
}  // namespace voxstore::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  voxstore::fuzz::FuzzOne(voxstore::fuzz::AsText(data, size));
  return 0;
}
