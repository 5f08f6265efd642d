#include "index/store/store_step.h"

#include <chrono>
#include <thread>

#include "index/step/step_box_source.h"
#include "index/step/step_histogram.h"

namespace voxstore::index {
namespace {

// Attempts of StoreStep::Open; the waits between them double from 1 ms to at most 64 ms (about
// 1.2 s in all), longer than a partitioned ingest takes between its partitions' publishes and its
// top catalog's. An error that persists while no catalog changes is the store's own (a damaged
// file): after kSettledAttempts (127 ms of waits) it is returned, or for one partition's catalog
// left to the rank that opens that partition.
constexpr int kOpenAttempts = 24;
constexpr int kSettledAttempts = 7;

// The catalogs' bytes (an error's text where one cannot be read): what a writer changes.
std::string CatalogsText(FileSystem* fs, const std::string& dir) {
  auto text = [&](const std::string& path) {
    auto read = ReadFileToString(fs, path);
    return read.ok() ? *read : read.status().message();
  };
  std::string all = text(JoinPath(dir, kCatalogFileName));
  auto store = OpenPartitionedStore(fs, dir);
  if (store.ok() && store->partitions() > 1) {
    for (int r = 0; r < store->partitions(); ++r) all += text(JoinPath(store->layout.PartitionPath(r), kCatalogFileName));
  }
  return all;
}

// The directory each catalog lists for `timestep` ("" where it lists none): what a pin holds.
std::vector<std::string> StepDirectories(const PartitionedStore& store, int64_t timestep) {
  std::vector<std::string> dirs;
  auto top = store.catalog.Find(timestep);
  dirs.push_back(top ? top->directory : "");
  for (const std::optional<Catalog>& part : store.partition_catalogs) {
    auto e = part ? part->Find(timestep) : std::nullopt;
    dirs.push_back(e ? e->directory : "");
  }
  return dirs;
}

// The store's catalogs now, with every partition's step checked against the top catalog. With
// `lenient`, a partition that fails the check gets no snapshot instead: its error is then the one
// the rank that opens it reports (the other ranks of a distributed query never read it).
Result<PartitionedStore> ReadStore(FileSystem* fs, const std::string& dir, int64_t timestep, bool lenient) {
  VOXSTORE_ASSIGN_OR_RETURN(PartitionedStore store, OpenPartitionedStore(fs, dir));
  if (!store.catalog.Find(timestep)) return store;  // the caller names the steps there are
  std::vector<std::optional<Catalog>> parts;
  for (int r = 0; r < store.partitions(); ++r) {
    auto part = OpenPartitionCatalog(fs, store, r);
    Status checked = part.ok() ? CheckPartitionStep(store, r, *part, timestep) : part.status();
    if (!checked.ok() && !lenient) return checked;
    parts.push_back(checked.ok() ? std::optional<Catalog>(std::move(*part)) : std::nullopt);
  }
  store.partition_catalogs = std::move(parts);
  return store;
}

// Pins the step's directory in the store and, when partitioned, in every partition. A pin that
// cannot be written (a read-only store, which no writer can change either) is left out.
std::vector<std::unique_ptr<ReaderPin>> PinStep(FileSystem* fs, const PartitionedStore& store, int64_t timestep) {
  std::vector<std::unique_ptr<ReaderPin>> pins;
  auto pin = [&](const Catalog& catalog) {
    auto held = ReaderPin::Acquire(fs, catalog.dir(), catalog.Find(timestep)->directory);
    if (held.ok()) pins.push_back(std::move(*held));
  };
  pin(store.catalog);
  if (store.partitions() > 1) {
    for (const std::optional<Catalog>& part : store.partition_catalogs) {
      if (part) pin(*part);
    }
  }
  return pins;
}

}  // namespace

Result<std::shared_ptr<const StoreStep>> StoreStep::Open(FileSystem* fs, const std::string& dir, int64_t timestep,
                                                         const OpenStepOptions& options) {
  Status last = Status::Ok();
  auto wait = std::chrono::milliseconds(1);
  std::string catalogs;
  int settled = 0;  // failed attempts in a row with the catalogs unchanged
  for (int attempt = 0; attempt <= kOpenAttempts; ++attempt) {
    // Once the error has settled (or the attempts are spent), a partition that fails its check is
    // left to fail where it is opened.
    bool lenient = attempt == kOpenAttempts;
    if (attempt > 0) {
      std::string now = CatalogsText(fs, dir);
      settled = now == catalogs ? settled + 1 : 0;
      lenient = lenient || settled >= kSettledAttempts;
      catalogs = std::move(now);
      if (!lenient) {
        std::this_thread::sleep_for(wait);
        wait = std::min(wait * 2, std::chrono::milliseconds(64));
      }
    }
    auto store = ReadStore(fs, dir, timestep, lenient);
    if (!store.ok()) {
      last = store.status();  // e.g. a partition holding a newer ingest than the top catalog lists yet
      if (lenient) return last;
      continue;
    }
    if (!store->catalog.Find(timestep)) {
      return Status::NotFound("store " + dir + ": no time step " + std::to_string(timestep) + " (has " +
                              DescribeTimesteps(store->catalog.timesteps()) + ")");
    }
    std::vector<std::unique_ptr<ReaderPin>> pins = PinStep(fs, *store, timestep);
    // A writer that published before the pins existed may be removing the pinned generation.
    auto now = ReadStore(fs, dir, timestep, lenient);
    if (!now.ok()) {
      last = now.status();
      continue;
    }
    if (StepDirectories(*now, timestep) != StepDirectories(*store, timestep)) {
      last = Status::IOError("store " + dir + ": time step " + std::to_string(timestep) +
                             " was replaced while it was opened, " + std::to_string(kOpenAttempts) +
                             " times in a row");
      continue;
    }
    return std::shared_ptr<const StoreStep>(new StoreStep(fs, std::move(*store), timestep, options, std::move(pins)));
  }
  return last;
}

StoreStep::StoreStep(FileSystem* fs, PartitionedStore store, int64_t timestep, const OpenStepOptions& options,
                     std::vector<std::unique_ptr<ReaderPin>> pins)
    : fs_(fs), pins_(std::move(pins)), store_(std::move(store)), entry_(*store_.catalog.Find(timestep)),
      options_(options), partitions_(static_cast<size_t>(store_.partitions())) {}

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
