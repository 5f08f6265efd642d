#include "index/store/store_step.h"

#include "index/step/step_box_source.h"
#include "index/step/step_histogram.h"

namespace voxstore::index {

StoreStep::StoreStep(FileSystem* fs, PartitionedStore store, int64_t timestep, const OpenStepOptions& options)
    : fs_(fs), store_(std::move(store)), entry_(*store_.catalog.Find(timestep)), options_(options),
      partitions_(static_cast<size_t>(store_.partitions())) {}

Result<const TimeStep*> StoreStep::Partition(int r) const {
  if (r < 0 || r >= partitions()) {
    return Status::InvalidArgument("store " + store_.catalog.dir() + " has " + std::to_string(partitions()) +
                                   " partition(s); no partition " + std::to_string(r));
  }
  std::lock_guard lock(mu_);
  std::unique_ptr<TimeStep>& slot = partitions_[static_cast<size_t>(r)];
  if (!slot) {
    VOXSTORE_ASSIGN_OR_RETURN(TimeStep step, OpenPartitionTimeStep(fs_, store_, r, entry_.timestep, options_.brick_io));
    slot = std::make_unique<TimeStep>(std::move(step));
  }
  return slot.get();
}

Result<std::shared_ptr<const StepMetacells>> StoreStep::Metacells() const {
  std::lock_guard lock(mu_);
  if (!metacells_) {
    VOXSTORE_ASSIGN_OR_RETURN(std::unique_ptr<StepMetacells> opened,
                              OpenStepMetacells(fs_, store_, entry_.timestep, options_.brick_io));
    metacells_ = std::move(opened);
  }
  return metacells_;
}

Result<std::unique_ptr<VolumeSource>> StoreStep::ReadBox(const VoxelBox& box) const {
  VOXSTORE_ASSIGN_OR_RETURN(std::shared_ptr<const StepMetacells> metacells, Metacells());
  if (metacells->parts.empty()) {
    return Status::Unsupported("time step " + std::to_string(timestep()) + " of store " + store_.catalog.dir() +
                               ": written by an earlier voxstore (no metacell map); ingest it again to read boxes back");
  }
  return NewStepBoxSource(std::move(metacells), box);
}

Result<StepHistogram> StoreStep::Histogram() const { return ReadStepHistogram(fs_, store_, timestep()); }

const StoreStep& AsStoreStep(const Step& step) { return static_cast<const StoreStep&>(step); }

}  // namespace voxstore::index
