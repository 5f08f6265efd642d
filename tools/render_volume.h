// What `voxstore render` and `voxstore bench render` share to get a volume to render: a store's
// time step (index/step/step_metacells.h: its metacells in every partition's bricks), the isovalue
// check, and the paged volume of one block size.
// Thread safety: plain functions.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "index/step/step_metacells.h"
#include "render/paged_volume.h"
#include "voxstore/scalar_type.h"
#include "voxstore/status.h"
#include "voxstore/volume_info.h"
#include "voxstore/file_system.h"

namespace voxstore::tools {

struct StoreStep {
  std::string store;
  int64_t timestep = 0;
  VolumeInfo info;
  std::shared_ptr<const index::StepMetacells> metacells;
};

// Opens `timestep` of `store` for rendering.
Result<StoreStep> OpenStoreStep(FileSystem* fs, const std::string& store, int64_t timestep);
// Opens the step's blocks of b^3 cells.
Result<std::unique_ptr<render::PagedVolume>> OpenStepVolume(FileSystem* fs, const StoreStep& step, int b,
                                                            size_t cache_budget_bytes);
// `iso` must lie in `type`'s range ("--iso X: outside the uint8 range [0, 255]").
Status CheckIsoValue(double iso, ScalarType type);

}  // namespace voxstore::tools
