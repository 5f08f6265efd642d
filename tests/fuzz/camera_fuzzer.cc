// Camera JSON (render/camera.cc), read as `voxstore render --camera FILE` reads it, and checked
// with ValidateCamera; a valid camera is written back and parsed again (CameraToJson round trip).
#include "render/camera.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace voxstore;
  std::unique_ptr<FileSystem> fs = fuzz::FileSystemWith("camera.json", fuzz::AsText(data, size));
  auto text = ReadFileToString(fs.get(), "camera.json");
  if (!text.ok()) return 0;
  auto camera = render::ParseCameraJson(*text, "camera.json");
  if (!camera.ok() || !render::ValidateCamera(*camera, "camera.json").ok()) return 0;
  if (!render::ParseCameraJson(render::CameraToJson(*camera), "round trip").ok()) __builtin_trap();
  return 0;
}
