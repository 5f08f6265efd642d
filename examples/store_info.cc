// Lists the time steps of a store: store_info STORE_DIR.
#include <voxstore/store.h>

#include <iostream>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: store_info STORE_DIR\n";
    return 2;
  }
  auto store = voxstore::Store::Open(argv[1]);
  auto info = store.ok() ? (*store)->Info() : voxstore::Result<voxstore::StoreInfo>(store.status());
  if (!info.ok()) {
    std::cerr << "store_info: " << info.status().message() << "\n";
    return 1;
  }
  const voxstore::Dims& dims = info->description.volume.dims;
  std::cout << argv[1] << ": " << dims.x << "x" << dims.y << "x" << dims.z << " "
            << voxstore::ScalarTypeName(info->description.volume.type) << ", " << info->steps.size() << " step(s)\n";
  for (const voxstore::StepInfo& step : info->steps)
    std::cout << "  t=" << step.entry.timestep << ": " << step.entry.stats.metacells << " metacells, " << step.bytes
              << " bytes\n";
  return 0;
}
