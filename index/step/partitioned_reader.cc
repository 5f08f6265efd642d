#include "index/step/partitioned_reader.h"

namespace voxstore::index {
namespace {

std::string TokenText(std::optional<uint64_t> token) { return token ? std::to_string(*token) : "none"; }

}  // namespace

Result<PartitionedStore> OpenPartitionedStore(FileSystem* fs, const std::string& dir) {
  VOXSTORE_ASSIGN_OR_RETURN(Catalog catalog, Catalog::Open(fs, dir));
  const int p = catalog.description().partitions;
  if (p == 1) return PartitionedStore{std::move(catalog), PartitionLayout{dir, {"."}}, {}};
  VOXSTORE_ASSIGN_OR_RETURN(PartitionLayout layout, ReadPartitionLayout(fs, dir));
  if (layout.partitions() != p) {
    return Status::Corruption(JoinPath(dir, kPartitionLayoutFileName) + ": lists " +
                              std::to_string(layout.partitions()) + " partitions, the catalog expects " +
                              std::to_string(p));
  }
  return PartitionedStore{std::move(catalog), std::move(layout), {}};
}

Result<Catalog> OpenPartitionCatalog(FileSystem* fs, const PartitionedStore& store, int r) {
  if (!store.partition_catalogs.empty() && store.partition_catalogs[static_cast<size_t>(r)]) {
    return store.partition_catalogs[static_cast<size_t>(r)]->Copy();
  }
  if (store.partitions() == 1) return Catalog::Open(fs, store.catalog.dir());
  const std::string path = store.layout.PartitionPath(r);
  const std::string what = "store " + store.catalog.dir() + ": partition " + std::to_string(r) + " (" + path + ")";
  auto part = Catalog::Open(fs, path);
  if (!part.ok()) return part.status().WithContext(what);
  StoreDescription expected = store.catalog.description();
  expected.partitions = 1;
  if (!(part->description() == expected)) {
    return Status::Corruption(what + ": describes another dataset than the store's catalog");
  }
  return part;
}

Status CheckPartitionStep(const PartitionedStore& store, int r, const Catalog& partition, int64_t timestep) {
  const auto top = store.catalog.Find(timestep);
  if (!top) {
    return Status::NotFound("store " + store.catalog.dir() + ": no time step " + std::to_string(timestep) + " (has " +
                            DescribeTimesteps(store.catalog.timesteps()) + ")");
  }
  if (store.partitions() == 1) return Status::Ok();
  const auto part = partition.Find(timestep);
  const std::string what = "store " + store.catalog.dir() + ": partition " + std::to_string(r) + " (" +
                           partition.dir() + ")";
  if (!part) {
    return Status::Corruption(what + " has no time step " + std::to_string(timestep) +
                              " (an interrupted ingest? ingest the step again)");
  }
  if (IngestToken(*part) != IngestToken(*top)) {
    return Status::Corruption(what + " holds time step " + std::to_string(timestep) + " of ingest " +
                              TokenText(IngestToken(*part)) + ", the store lists ingest " +
                              TokenText(IngestToken(*top)) + " (an interrupted ingest? ingest the step again)");
  }
  return Status::Ok();
}

Result<TimeStep> OpenPartitionTimeStep(FileSystem* fs, const PartitionedStore& store, int r, int64_t timestep,
                                       const FileOptions& brick_file_options) {
  VOXSTORE_ASSIGN_OR_RETURN(Catalog partition, OpenPartitionCatalog(fs, store, r));
  VOXSTORE_RETURN_IF_ERROR(CheckPartitionStep(store, r, partition, timestep));
  return OpenTimeStep(fs, partition, timestep, brick_file_options);
}

Result<std::map<std::string, uint64_t>> StepFileBytes(FileSystem* fs, const PartitionedStore& store, int64_t timestep) {
  std::map<std::string, uint64_t> bytes;
  for (int r = 0; r < store.partitions(); ++r) {
    VOXSTORE_ASSIGN_OR_RETURN(Catalog part, OpenPartitionCatalog(fs, store, r));
    VOXSTORE_RETURN_IF_ERROR(CheckPartitionStep(store, r, part, timestep));
    const std::string dir = part.StepPath(*part.Find(timestep));
    VOXSTORE_ASSIGN_OR_RETURN(std::vector<std::string> names, fs->ListDir(dir));
    for (const std::string& name : names) {
      VOXSTORE_ASSIGN_OR_RETURN(uint64_t size, fs->GetFileSize(JoinPath(dir, name)));
      bytes[name] += size;
    }
  }
  return bytes;
}

}  // namespace voxstore::index
