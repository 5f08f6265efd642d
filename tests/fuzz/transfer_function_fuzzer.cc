// Transfer function JSON (render/transfer_function_json.cc), read as `voxstore render --tf FILE`
// reads it, then evaluated across values and gradients and bounded over boxes as DVR does.
#include "render/transfer_function.h"
#include "tests/fuzz/fuzz_support.h"

namespace voxstore::fuzz {
namespace {

void FuzzOne(std::string_view input) {
  std::unique_ptr<FileSystem> fs = FileSystemWith("tf.json", input);
  auto text = ReadFileToString(fs.get(), "tf.json");
  if (!text.ok()) return;
  auto tf = render::ParseTransferFunctionJson(*text, "tf.json");
  if (!tf.ok()) return;
  (void)tf->PeakOpacity();
  for (double v = -1; v <= 4100; v += 41) {
    for (double g = 0; g <= 400; g += 100) {
      (void)tf->Evaluate(v, g);
      (void)tf->MaxOpacity(v, v + 41, g, g + 100);
      (void)tf->MinOpacityBound(v, v + 41, g, g + 100);
    }
  }
}

}  // namespace
}  // namespace voxstore::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  voxstore::fuzz::FuzzOne(voxstore::fuzz::AsText(data, size));
  return 0;
}
