// voxstore info: the store inspector — grid, steps, Table 4.1's figures per step, and --verify.
// A partitioned store also shows its partition directories and each partition's metacells per step;
// --verify then checks every partition (its ingest token and every checksum).
#include <cmath>
#include <nlohmann/json.hpp>
#include <ostream>

#include "index/step/partitioned_reader.h"
#include "index/step/step_metacells.h"
#include "index/step/time_step_reader.h"
#include "storage/store/catalog.h"
#include "tools/command.h"
#include "tools/format.h"

namespace voxstore::tools {

namespace po = boost::program_options;

namespace {

nlohmann::json StepJson(const TimeStepEntry& e) {
  const TimeStepStats& s = e.stats;
  nlohmann::json j = {{"timestep", e.timestep},
                      {"directory", e.directory},
                      {"metacells", s.metacells},
                      {"distinct_intervals", s.distinct_intervals},
                      {"distinct_endpoints", s.distinct_endpoints},
                      {"index_bytes", s.index_bytes},
                      {"standard_index_bytes", s.standard_index_bytes},
                      {"data_bytes", s.data_bytes},
                      {"raw_bytes", s.raw_bytes},
                      {"record_bytes", s.record_bytes},
                      {"compression_ratio", s.data_bytes ? static_cast<double>(s.raw_bytes) / s.data_bytes : 1.0}};
  for (const auto& [k, v] : s.extra) {
    // Counts and ingest tokens are integers: print them as such.
    if (std::floor(v) == v && std::fabs(v) < 9007199254740992.0) {
      j[k] = static_cast<int64_t>(v);
    } else {
      j[k] = v;
    }
  }
  return j;
}

// Stored metacells of each partition per listed step (empty vectors for a plain store).
Result<std::vector<std::vector<uint64_t>>> PartitionMetacells(FileSystem* fs, const index::PartitionedStore& store,
                                                              const std::vector<TimeStepEntry>& entries) {
  std::vector<std::vector<uint64_t>> out(entries.size());
  if (store.partitions() == 1) return out;
  for (int r = 0; r < store.partitions(); ++r) {
    VOXSTORE_ASSIGN_OR_RETURN(Catalog part, index::OpenPartitionCatalog(fs, store, r));
    for (size_t i = 0; i < entries.size(); ++i) {
      VOXSTORE_RETURN_IF_ERROR(index::CheckPartitionStep(store, r, part, entries[i].timestep));
      out[i].push_back(part.Find(entries[i].timestep)->stats.metacells);
    }
  }
  return out;
}

uint64_t SumBytes(const std::map<std::string, uint64_t>& files) {
  uint64_t sum = 0;
  for (const auto& [name, n] : files) sum += n;
  return sum;
}

std::string JoinNumbers(const std::vector<uint64_t>& values) {
  std::string out;
  for (size_t i = 0; i < values.size(); ++i) out += (i ? ", " : "") + std::to_string(values[i]);
  return out;
}

}  // namespace

int RunInfo(const std::vector<std::string>& args, CommandContext& ctx) {
  po::options_description options("info options");
  std::string store;
  int64_t only = -1;
  bool json = false, verify = false;
  options.add_options()
      ("store", po::value(&store)->required(), "store directory")
      ("timestep", po::value(&only), "show only this time step")
      ("json", po::bool_switch(&json), "print one JSON object")
      ("verify", po::bool_switch(&verify), "re-read every chunk and index and check their checksums");
  po::variables_map vm;
  bool help = false;
  if (!ParseCommandLine("info", options, args, ctx, &vm, &help)) return 2;
  if (help) return 0;

  auto partitioned = index::OpenPartitionedStore(ctx.fs, store);
  if (!partitioned.ok()) return ReportError("info", partitioned.status(), ctx);
  const Catalog* catalog = &partitioned->catalog;
  std::vector<TimeStepEntry> entries;
  for (const auto& e : catalog->entries()) {
    if (only < 0 || e.timestep == only) entries.push_back(e);
  }
  if (only >= 0 && entries.empty()) {
    return ReportError("info", Status::NotFound("store " + store + ": no time step " + std::to_string(only) +
                                                " (has " + index::DescribeTimesteps(*catalog) + ")"), ctx);
  }
  if (verify) {
    for (const auto& e : entries) {
      for (int r = 0; r < partitioned->partitions(); ++r) {
        auto step = index::OpenPartitionTimeStep(ctx.fs, *partitioned, r, e.timestep);
        Status s = step.ok() ? step->bricks->VerifyAll() : step.status();
        if (!s.ok()) return ReportError("info", s, ctx);
      }
      // The metacell maps (their checksums are checked on opening).
      auto metacells = index::OpenStepMetacells(ctx.fs, store, e.timestep);
      if (!metacells.ok()) return ReportError("info", metacells.status(), ctx);
    }
  }
  // Bytes on disk: every file of each listed step, and of the whole store.
  std::vector<std::map<std::string, uint64_t>> files;
  uint64_t store_bytes = 0;
  for (const auto& e : partitioned->catalog.entries()) {
    auto bytes = index::StepFileBytes(ctx.fs, *partitioned, e.timestep);
    if (!bytes.ok()) return ReportError("info", bytes.status(), ctx);
    for (const auto& [name, n] : *bytes) store_bytes += n;
    if (only < 0 || e.timestep == only) files.push_back(std::move(*bytes));
  }
  auto per_partition = PartitionMetacells(ctx.fs, *partitioned, entries);
  if (!per_partition.ok()) return ReportError("info", per_partition.status(), ctx);

  const StoreDescription& d = catalog->description();
  uint64_t index_total = 0;
  for (const auto& e : catalog->entries()) index_total += e.stats.index_bytes;
  auto catalog_size = ctx.fs->GetFileSize(JoinPath(store, kCatalogFileName));
  const uint64_t catalog_bytes = catalog_size.ok() ? *catalog_size : 0;
  store_bytes += catalog_bytes;
  if (partitioned->partitions() > 1) {
    for (int r = 0; r < partitioned->partitions(); ++r) {
      auto part_catalog = ctx.fs->GetFileSize(JoinPath(partitioned->layout.PartitionPath(r), kCatalogFileName));
      if (part_catalog.ok()) store_bytes += *part_catalog;
    }
    auto layout_size = ctx.fs->GetFileSize(JoinPath(store, index::kPartitionLayoutFileName));
    if (layout_size.ok()) store_bytes += *layout_size;
  }
  if (json) {
    nlohmann::json j = {{"dims", {d.volume.dims.x, d.volume.dims.y, d.volume.dims.z}},
                        {"type", ScalarTypeName(d.volume.type)},
                        {"spacing", d.volume.spacing},
                        {"metacell_size", d.metacell_size},
                        {"partitions", d.partitions},
                        {"compression", CompressionName(d.compression)},
                        {"catalog_bytes", catalog_bytes},
                        {"all_index_bytes", index_total},
                        {"store_bytes", store_bytes},
                        {"timesteps", nlohmann::json::array()}};
    if (verify) j["verified"] = true;
    if (partitioned->partitions() > 1) j["partition_dirs"] = partitioned->layout.dirs;
    for (size_t i = 0; i < entries.size(); ++i) {
      j["timesteps"].push_back(StepJson(entries[i]));
      j["timesteps"].back()["files"] = files[i];
      j["timesteps"].back()["step_bytes"] = SumBytes(files[i]);
      if (partitioned->partitions() > 1) j["timesteps"].back()["partition_metacells"] = (*per_partition)[i];
    }
    ctx.out << j.dump() << "\n";
    return 0;
  }
  ctx.out << "store " << store << ": " << DimsToString(d.volume.dims) << " " << ScalarTypeName(d.volume.type)
          << ", spacing " << d.volume.spacing[0] << " " << d.volume.spacing[1] << " " << d.volume.spacing[2]
          << ", metacells of " << d.metacell_size << "^3 cells, compression " << CompressionName(d.compression) << ", "
          << catalog->entries().size() << " time step(s) (" << index::DescribeTimesteps(*catalog) << ")\n";
  ctx.out << "catalog " << FormatBytes(catalog_bytes) << " + indexes of all steps " << FormatBytes(index_total)
          << "; the whole store " << FormatBytes(store_bytes) << " on disk\n";
  if (partitioned->partitions() > 1) {
    ctx.out << d.partitions << " partitions:";
    for (int r = 0; r < partitioned->partitions(); ++r) ctx.out << " " << partitioned->layout.PartitionPath(r);
    ctx.out << "\n";
  }
  for (size_t i = 0; i < entries.size(); ++i) {
    const TimeStepEntry& e = entries[i];
    const TimeStepStats& s = e.stats;
    ctx.out << "  t=" << e.timestep << ": N=" << s.metacells << " metacells, " << s.distinct_intervals
            << " distinct intervals, n=" << s.distinct_endpoints << " endpoints; index " << FormatBytes(s.index_bytes)
            << " (standard interval tree " << FormatBytes(s.standard_index_bytes) << "), data "
            << FormatBytes(s.data_bytes) << " (records " << FormatBytes(s.raw_bytes) << ", ratio "
            << FormatFixed(s.data_bytes ? static_cast<double>(s.raw_bytes) / s.data_bytes : 1.0, 2) << ")\n";
    ctx.out << "    files:";
    for (const auto& [name, n] : files[i]) ctx.out << " " << name << " " << FormatBytes(n);
    ctx.out << "; step " << FormatBytes(SumBytes(files[i])) << "\n";
    if (partitioned->partitions() > 1) ctx.out << "    metacells per partition: " << JoinNumbers((*per_partition)[i]) << "\n";
  }
  if (verify) {
    ctx.out << "verified: every chunk and index checksum matches"
            << (partitioned->partitions() > 1 ? " in every partition, and their ingest tokens agree" : "") << "\n";
  }
  return 0;
}

}  // namespace voxstore::tools
