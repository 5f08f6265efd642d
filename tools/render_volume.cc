#include "tools/render_volume.h"

#include "tools/format.h"

namespace voxstore::tools {

Result<StoreStep> OpenStoreStep(FileSystem* fs, const std::string& store, int64_t timestep) {
  VOXSTORE_ASSIGN_OR_RETURN(std::unique_ptr<index::StepMetacells> metacells,
                            index::OpenStepMetacells(fs, store, timestep));
  StoreStep step;
  step.store = store;
  step.timestep = timestep;
  step.info = metacells->info;
  step.metacells = std::move(metacells);
  return step;
}

Result<std::unique_ptr<render::PagedVolume>> OpenStepVolume(FileSystem* fs, const StoreStep& step, int b,
                                                            size_t cache_budget_bytes) {
  return render::OpenStepPagedVolume(fs, step.metacells, b, cache_budget_bytes);
}

Status CheckIsoValue(double iso, ScalarType type) {
  if (iso >= ScalarTypeLowest(type) && iso <= ScalarTypeMax(type)) return Status::Ok();
  return Status::InvalidArgument("--iso " + FormatFixed(iso, 3) + ": outside the " + std::string(ScalarTypeName(type)) +
                                 " range [" + FormatFixed(ScalarTypeLowest(type), 0) + ", " +
                                 FormatFixed(ScalarTypeMax(type), 0) + "]");
}

}  // namespace voxstore::tools
