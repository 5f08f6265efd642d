#include "storage/store/catalog.h"

#include <algorithm>
#include <cctype>
#include <cstdio>

#include "storage/metacell/metacell_grid.h"
#include "storage/store/catalog_json.h"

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

// Removes `path` and everything below it; stops at the first failure.
Status RemoveTree(FileSystem* fs, const std::string& path) {
  VOXSTORE_ASSIGN_OR_RETURN(std::vector<std::string> names, fs->ListDir(path));
  for (const std::string& name : names) {
    const std::string child = JoinPath(path, name);
    VOXSTORE_RETURN_IF_ERROR(fs->IsDirectory(child) ? RemoveTree(fs, child) : fs->RemoveFile(child));
  }
  return fs->RemoveDir(path);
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
  if (fs->FileExists(JoinPath(dir, kCatalogFileName))) {
    VOXSTORE_ASSIGN_OR_RETURN(Catalog catalog, Open(fs, dir));
    VOXSTORE_RETURN_IF_ERROR(CompareDescriptions(dir, catalog.description(), description));
    return catalog;
  }
  VOXSTORE_RETURN_IF_ERROR(fs->CreateDirs(dir));
  CatalogContents contents;
  contents.description = description;
  VOXSTORE_RETURN_IF_ERROR(WriteFileAtomically(fs, JoinPath(dir, kCatalogFileName), CatalogToJson(contents)));
  return Open(fs, dir);
}

Result<Catalog> Catalog::Open(FileSystem* fs, const std::string& dir) {
  if (!fs->IsDirectory(dir)) return Status::NotFound(dir + ": not a voxstore store (no such directory)");
  const std::string path = JoinPath(dir, kCatalogFileName);
  if (!fs->FileExists(path)) return Status::NotFound(dir + ": not a voxstore store (no catalog.json)");
  VOXSTORE_ASSIGN_OR_RETURN(std::string text, ReadFileToString(fs, path));
  VOXSTORE_ASSIGN_OR_RETURN(CatalogContents contents, CatalogFromJson(text, path));
  Catalog catalog(fs, dir, contents.description, std::move(contents.steps));
  VOXSTORE_ASSIGN_OR_RETURN(catalog.stale_, catalog.UnpublishedDirectories());
  return catalog;
}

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

Result<std::vector<std::string>> Catalog::UnpublishedDirectories() const {
  VOXSTORE_ASSIGN_OR_RETURN(std::vector<std::string> names, fs_->ListDir(dir_));
  std::vector<std::string> out;
  for (const std::string& name : names) {
    int64_t t = 0;
    uint64_t g = 0;
    const bool published = std::any_of(steps_.begin(), steps_.end(), [&](const TimeStepEntry& e) { return e.directory == name; });
    if (ParseStepDirectoryName(name, &t, &g) && !published && fs_->IsDirectory(JoinPath(dir_, name))) {
      out.push_back(name);
    }
  }
  return out;
}

Result<StepWriter> Catalog::BeginStep(int64_t timestep) {
  if (timestep < 0 || timestep > kMaxTimestep) {
    return Status::InvalidArgument("store " + dir_ + ": time step " + std::to_string(timestep) + " is outside [0, " +
                                   std::to_string(kMaxTimestep) + "]");
  }
  std::lock_guard<std::mutex> lock(*mu_);
  VOXSTORE_ASSIGN_OR_RETURN(std::vector<std::string> names, fs_->ListDir(dir_));
  uint64_t generation = 0;
  for (const std::string& name : names) {
    int64_t t = 0;
    uint64_t g = 0;
    if (ParseStepDirectoryName(name, &t, &g) && t == timestep) generation = std::max(generation, g);
  }
  StepWriter writer;
  writer.timestep = timestep;
  writer.directory = StepDirectoryName(timestep, generation + 1);
  writer.path = JoinPath(dir_, writer.directory);
  VOXSTORE_RETURN_IF_ERROR(fs_->CreateDirs(writer.path));
  return writer;
}

Status Catalog::PublishStep(const TimeStepEntry& entry) {
  int64_t t = 0;
  uint64_t g = 0;
  if (!ParseStepDirectoryName(entry.directory, &t, &g) || t != entry.timestep) {
    return Status::InvalidArgument("store " + dir_ + ": '" + entry.directory +
                                   "' is not a step directory of time step " + std::to_string(entry.timestep));
  }
  const std::string step_path = JoinPath(dir_, entry.directory);
  if (!fs_->IsDirectory(step_path)) return Status::NotFound(step_path + ": no such step directory");

  std::lock_guard<std::mutex> lock(*mu_);
  std::vector<TimeStepEntry> steps = steps_;
  auto it = std::lower_bound(steps.begin(), steps.end(), entry.timestep,
                             [](const TimeStepEntry& e, int64_t step) { return e.timestep < step; });
  std::string replaced;
  if (it != steps.end() && it->timestep == entry.timestep) {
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
  steps_ = std::move(steps);

  if (!replaced.empty()) RemoveDirectory(replaced);
  for (const std::string& name : stale_) {
    if (name != entry.directory) RemoveDirectory(name);
  }
  stale_.clear();
  return Status::Ok();
}

void Catalog::RemoveDirectory(const std::string& name) {
  // Best effort: a directory left behind is unpublished, found again by the next Open().
  (void)RemoveTree(fs_, JoinPath(dir_, name));
}

}  // namespace voxstore
