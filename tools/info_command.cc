// voxstore info: the store inspector — grid, steps, Table 4.1's figures per step, and --verify.
#include <nlohmann/json.hpp>
#include <ostream>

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
  for (const auto& [k, v] : s.extra) j[k] = v;
  return j;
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

  auto catalog = Catalog::Open(ctx.fs, store);
  if (!catalog.ok()) return ReportError("info", catalog.status(), ctx);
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
      auto step = index::OpenTimeStep(ctx.fs, *catalog, e.timestep);
      Status s = step.ok() ? step->bricks->VerifyAll() : step.status();
      if (!s.ok()) return ReportError("info", s, ctx);
    }
  }

  const StoreDescription& d = catalog->description();
  uint64_t index_total = 0;
  for (const auto& e : catalog->entries()) index_total += e.stats.index_bytes;
  auto catalog_size = ctx.fs->GetFileSize(JoinPath(store, kCatalogFileName));
  const uint64_t catalog_bytes = catalog_size.ok() ? *catalog_size : 0;
  if (json) {
    nlohmann::json j = {{"dims", {d.volume.dims.x, d.volume.dims.y, d.volume.dims.z}},
                        {"type", ScalarTypeName(d.volume.type)},
                        {"spacing", d.volume.spacing},
                        {"metacell_size", d.metacell_size},
                        {"partitions", d.partitions},
                        {"compression", CompressionName(d.compression)},
                        {"catalog_bytes", catalog_bytes},
                        {"all_index_bytes", index_total},
                        {"timesteps", nlohmann::json::array()}};
    if (verify) j["verified"] = true;
    for (const auto& e : entries) j["timesteps"].push_back(StepJson(e));
    ctx.out << j.dump() << "\n";
    return 0;
  }
  ctx.out << "store " << store << ": " << DimsToString(d.volume.dims) << " " << ScalarTypeName(d.volume.type)
          << ", spacing " << d.volume.spacing[0] << " " << d.volume.spacing[1] << " " << d.volume.spacing[2]
          << ", metacells of " << d.metacell_size << "^3 cells, compression " << CompressionName(d.compression) << ", "
          << catalog->entries().size() << " time step(s) (" << index::DescribeTimesteps(*catalog) << ")\n";
  ctx.out << "catalog " << FormatBytes(catalog_bytes) << " + indexes of all steps " << FormatBytes(index_total) << "\n";
  for (const auto& e : entries) {
    const TimeStepStats& s = e.stats;
    ctx.out << "  t=" << e.timestep << ": N=" << s.metacells << " metacells, " << s.distinct_intervals
            << " distinct intervals, n=" << s.distinct_endpoints << " endpoints; index " << FormatBytes(s.index_bytes)
            << " (standard interval tree " << FormatBytes(s.standard_index_bytes) << "), data "
            << FormatBytes(s.data_bytes) << " (records " << FormatBytes(s.raw_bytes) << ", ratio "
            << FormatFixed(s.data_bytes ? static_cast<double>(s.raw_bytes) / s.data_bytes : 1.0, 2) << ")\n";
  }
  if (verify) ctx.out << "verified: every chunk and index checksum matches\n";
  return 0;
}

}  // namespace voxstore::tools
