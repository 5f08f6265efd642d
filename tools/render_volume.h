// What `voxstore render` and `voxstore bench render` share to get a volume to render: a store's
// time step.
// Thread safety: plain functions.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "voxstore/status.h"
#include "voxstore/file_system.h"
#include "voxstore/store.h"

namespace voxstore::tools {

// Opens `timestep` of the store at `store` for rendering.
Result<std::shared_ptr<const Step>> OpenStoreStep(FileSystem* fs, const std::string& store, int64_t timestep);

}  // namespace voxstore::tools
