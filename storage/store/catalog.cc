#include "storage/store/catalog.h"

#include <algorithm>
#include <cctype>
#include <cstdio>

#include "storage/metacell/metacell_grid.h"
#include "storage/store/catalog_json.h"
#include "storage/store/reader_pin.h"

namespace voxstore {
namespace {

std::string SpacingToString(const std::array<double, 3>& s) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%g,%g,%g", s[0], s[1], s[2]);
  return buf;
}

// "store S: <what> A differs from the input's B" for the first field where the two differ.
Status CompareDescriptions(const std::string& dir, const StoreDescription& store, const StoreDescription& input) {
  auto differs = [&](const std::string& what, const std::string& a, const std::string& b) {
    return Status::InvalidArgument("store " + dir + ": " + what + a + " differs from the input's " + b);
  };
  auto grid = [](const StoreDescription& d) {
    return DimsToString(d.volume.dims) + " " + std::string(ScalarTypeName(d.volume.type));
  };
  if (store.volume.dims != input.volume.dims || store.volume.type != input.volume.type) {
    return differs("grid ", grid(store), grid(input));
  }
  if (store.metacell_size != input.metacell_size) {
    return differs("metacell size ", std::to_string(store.metacell_size), std::to_string(input.metacell_size));
  }
  if (store.partitions != input.partitions) {
    return differs("partition count ", std::to_string(store.partitions), std::to_string(input.partitions));
  }
  if (store.compression != input.compression) {
    return differs("compression ", std::string(CompressionName(store.compression)),
                   std::string(CompressionName(input.compression)));
  }
  if (store.volume.spacing != input.volume.spacing) {
    return differs("spacing ", SpacingToString(store.volume.spacing), SpacingToString(input.volume.spacing));
  }
  return Status::Ok();
}

Status ValidateDescription(const std::string& dir, const StoreDescription& d) {
  VOXSTORE_RETURN_IF_ERROR(MetacellGrid::Validate(d.volume.dims, d.metacell_size).WithContext("store " + dir));
  if (d.partitions < 1) {
    return Status::InvalidArgument("store " + dir + ": partition count " + std::to_string(d.partitions) +
                                   " must be at least 1");
  }
  return Status::Ok();
}

}  // namespace

std::string StepDirectoryName(int64_t timestep, uint64_t generation) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "t%06lld-%06llu", static_cast<long long>(timestep),
                static_cast<unsigned long long>(generation));
  return buf;
}

bool ParseStepDirectoryName(std::string_view name, int64_t* timestep, uint64_t* generation) {
  auto digits = [](std::string_view s) {
    return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
  };
  if (name.size() < 14 || name[0] != 't' || name[7] != '-' || name.size() > 27) return false;
  const std::string_view step = name.substr(1, 6), gen = name.substr(8);
  if (!digits(step) || !digits(gen) || gen.size() < 6) return false;
  *timestep = std::stoll(std::string(step));
  *generation = std::stoull(std::string(gen));
  return true;
}

Catalog::Catalog(FileSystem* fs, std::string dir, StoreDescription description, std::vector<TimeStepEntry> steps)
    : fs_(fs),
      dir_(std::move(dir)),
      description_(description),
      mu_(std::make_unique<std::mutex>()),
      steps_(std::move(steps)) {}

Result<Catalog> Catalog::Create(FileSystem* fs, const std::string& dir, const StoreDescription& description) {
  VOXSTORE_RETURN_IF_ERROR(ValidateDescription(dir, description));
  const std::string path = JoinPath(dir, kCatalogFileName);
  if (!fs->FileExists(path)) {
    VOXSTORE_RETURN_IF_ERROR(fs->CreateDirs(dir));
    // Two writers creating one store: the first writes catalog.json, the other then opens it.
    VOXSTORE_ASSIGN_OR_RETURN(std::unique_ptr<FileLock> lock, fs->LockFile(JoinPath(dir, kStoreLockFileName)));
    if (!fs->FileExists(path)) {
      CatalogContents contents;
      contents.description = description;
      VOXSTORE_RETURN_IF_ERROR(WriteFileAtomically(fs, path, CatalogToJson(contents)));
    }
  }
  VOXSTORE_ASSIGN_OR_RETURN(Catalog catalog, Open(fs, dir));
  VOXSTORE_RETURN_IF_ERROR(CompareDescriptions(dir, catalog.description(), description));
  return catalog;
}

Result<Catalog> Catalog::Open(FileSystem* fs, const std::string& dir) {
  if (!fs->IsDirectory(dir)) return Status::NotFound(dir + ": not a voxstore store (no such directory)");
  const std::string path = JoinPath(dir, kCatalogFileName);
  if (!fs->FileExists(path)) return Status::NotFound(dir + ": not a voxstore store (no catalog.json)");
  VOXSTORE_ASSIGN_OR_RETURN(std::string text, ReadFileToString(fs, path));
  VOXSTORE_ASSIGN_OR_RETURN(CatalogContents contents, CatalogFromJson(text, path));
  return Catalog(fs, dir, contents.description, std::move(contents.steps));
}

Catalog Catalog::Copy() const { return Catalog(fs_, dir_, description_, entries()); }

std::vector<int64_t> Catalog::timesteps() const {
  std::lock_guard<std::mutex> lock(*mu_);
  std::vector<int64_t> out;
  for (const TimeStepEntry& e : steps_) out.push_back(e.timestep);
  return out;
}

std::vector<TimeStepEntry> Catalog::entries() const {
  std::lock_guard<std::mutex> lock(*mu_);
  return steps_;
}

std::optional<TimeStepEntry> Catalog::Find(int64_t timestep) const {
  std::lock_guard<std::mutex> lock(*mu_);
  for (const TimeStepEntry& e : steps_) {
    if (e.timestep == timestep) return e;
  }
  return std::nullopt;
}

Result<StoreLock> Catalog::LockStore() const {
  StoreLock held;
  held.dir_ = dir_;
  VOXSTORE_ASSIGN_OR_RETURN(held.lock_, fs_->LockFile(JoinPath(dir_, kStoreLockFileName)));
  return held;
}

Result<std::vector<TimeStepEntry>> Catalog::ReadSteps() const {
  const std::string path = JoinPath(dir_, kCatalogFileName);
  VOXSTORE_ASSIGN_OR_RETURN(std::string text, ReadFileToString(fs_, path));
  VOXSTORE_ASSIGN_OR_RETURN(CatalogContents contents, CatalogFromJson(text, path));
  return std::move(contents.steps);
}

void Catalog::RemoveAbandonedDirectories(const std::vector<TimeStepEntry>& published, const std::string& keep) {
  auto names = fs_->ListDir(dir_);
  if (!names.ok()) return;  // best effort, like every removal here
  for (const std::string& name : *names) {
    int64_t t = 0;
    uint64_t g = 0;
    if (name == keep || !ParseStepDirectoryName(name, &t, &g)) continue;
    if (std::any_of(published.begin(), published.end(), [&](const TimeStepEntry& e) { return e.directory == name; })) {
      continue;
    }
    const std::string path = JoinPath(dir_, name);
    if (!fs_->IsDirectory(path)) continue;
    auto abandoned = WriterDirectory::IsAbandoned(fs_, path);
    if (abandoned.ok() && *abandoned) RemoveDirectory(name);
  }
}

Result<StepWriter> Catalog::BeginStep(int64_t timestep) {
  if (timestep < 0 || timestep > kMaxTimestep) {
    return Status::InvalidArgument("store " + dir_ + ": time step " + std::to_string(timestep) + " is outside [0, " +
                                   std::to_string(kMaxTimestep) + "]");
  }
  std::lock_guard<std::mutex> lock(*mu_);
  VOXSTORE_ASSIGN_OR_RETURN(StoreLock held, LockStore());
  VOXSTORE_ASSIGN_OR_RETURN(std::vector<TimeStepEntry> published, ReadSteps());
  VOXSTORE_ASSIGN_OR_RETURN(std::vector<std::string> names, fs_->ListDir(dir_));
  uint64_t generation = 0;
  for (const std::string& name : names) {
    int64_t t = 0;
    uint64_t g = 0;
    if (ParseStepDirectoryName(name, &t, &g) && t == timestep) generation = std::max(generation, g);
  }
  StepWriter writer;
  writer.timestep = timestep;
  // Created exclusively: a name taken meanwhile (by a writer outside the lock) is skipped.
  while (!writer.owner_) {
    ++generation;
    writer.directory = StepDirectoryName(timestep, generation);
    writer.path = JoinPath(dir_, writer.directory);
    VOXSTORE_ASSIGN_OR_RETURN(writer.owner_, WriterDirectory::CreateNew(fs_, writer.path));
  }
  RemoveAbandonedDirectories(published, writer.directory);
  steps_ = std::move(published);
  return writer;
}

Status Catalog::PublishStep(const TimeStepEntry& entry, StepWriter* step, const StoreLock* held) {
  int64_t t = 0;
  uint64_t g = 0;
  if (!ParseStepDirectoryName(entry.directory, &t, &g) || t != entry.timestep) {
    return Status::InvalidArgument("store " + dir_ + ": '" + entry.directory +
                                   "' is not a step directory of time step " + std::to_string(entry.timestep));
  }
  if (step != nullptr && (step->published() || step->directory != entry.directory)) {
    return Status::InvalidArgument("store " + dir_ + ": '" + entry.directory +
                                   "' is not the directory of this unpublished step writer");
  }
  if (held != nullptr && held->dir_ != dir_) {
    return Status::InvalidArgument("store " + dir_ + ": the writer lock held is that of store " + held->dir_);
  }
  const std::string step_path = JoinPath(dir_, entry.directory);

  std::lock_guard<std::mutex> lock(*mu_);
  std::optional<StoreLock> own_lock;
  if (held == nullptr) {
    VOXSTORE_ASSIGN_OR_RETURN(own_lock, LockStore());
  }
  if (!fs_->IsDirectory(step_path)) return Status::NotFound(step_path + ": no such step directory");
  // Other writers may have published since this catalog was read: apply this entry to theirs.
  VOXSTORE_ASSIGN_OR_RETURN(std::vector<TimeStepEntry> steps, ReadSteps());
  auto it = std::lower_bound(steps.begin(), steps.end(), entry.timestep,
                             [](const TimeStepEntry& e, int64_t s) { return e.timestep < s; });
  const bool present = it != steps.end() && it->timestep == entry.timestep;
  if (step == nullptr && (!present || it->directory != entry.directory)) {
    return Status::InvalidArgument("store " + dir_ + ": '" + entry.directory +
                                   "' is not the published directory of time step " + std::to_string(entry.timestep) +
                                   (present ? " (another writer published '" + it->directory + "')" : ""));
  }
  std::string replaced;
  if (present) {
    if (it->directory != entry.directory) replaced = it->directory;
    *it = entry;
  } else {
    steps.insert(it, entry);
  }
  // The step's files and its directory entry are durable before the catalog names them.
  VOXSTORE_RETURN_IF_ERROR(fs_->SyncDir(step_path));
  VOXSTORE_RETURN_IF_ERROR(fs_->SyncDir(dir_));
  CatalogContents contents{description_, steps};
  VOXSTORE_RETURN_IF_ERROR(WriteFileAtomically(fs_, JoinPath(dir_, kCatalogFileName), CatalogToJson(contents)));
  if (step != nullptr) {
    step->owner_->Keep();
    step->owner_.reset();
  }

  if (!replaced.empty()) RemoveDirectory(replaced);
  RemoveAbandonedDirectories(steps, entry.directory);
  steps_ = std::move(steps);
  return Status::Ok();
}

void Catalog::RemoveDirectory(const std::string& name) {
  // A reader may still open files of it (storage/store/reader_pin.h): a later writer removes it.
  if (HasLiveReaders(fs_, dir_, name)) return;
  // Best effort: a directory left behind is unpublished and ownerless, removed by a later writer.
  (void)RemoveTree(fs_, JoinPath(dir_, name));
}

}  // namespace voxstore
