#include "tools/render_volume.h"

namespace voxstore::tools {

Result<std::shared_ptr<const Step>> OpenStoreStep(FileSystem* fs, const std::string& store, int64_t timestep) {
  VOXSTORE_ASSIGN_OR_RETURN(std::unique_ptr<Store> opened, Store::Open(store, fs));
  return opened->OpenStep(timestep);
}

}  // namespace voxstore::tools
