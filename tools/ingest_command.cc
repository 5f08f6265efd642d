// voxstore ingest: turn a volume into a time step of a store, or with --partitions p of a
// partitioned store (Store::Ingest, voxstore/store.h).
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

#include "tools/cli_values.h"
#include "tools/command.h"
#include "tools/format.h"
#include "tools/source_options.h"
#include "tools/terminal_progress.h"
#include "voxstore/store.h"

namespace voxstore::tools {

namespace po = boost::program_options;

namespace {

// "a,b,c" → {"a", "b", "c"}.
std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) out.push_back(item);
  return out;
}

}  // namespace

int RunIngest(const std::vector<std::string>& args, CommandContext& ctx) {
  po::options_description options("ingest options");
  SourceArgs source_args;
  AddSourceOptions(&options, &source_args);
  std::string store, compress, budget, partition_dirs;
  int64_t timestep = 0;
  IngestOptions ingest;
  bool json = false;
  options.add_options()
      ("store", po::value(&store)->required(), "store directory (created when missing)")
      ("timestep", po::value(&timestep)->default_value(0), "time step to add or replace")
      ("metacell-size", po::value(&ingest.metacell_size)->default_value(8), "metacell size m: 4, 8 or 16")
      ("compress", po::value(&compress)->default_value("none"), "chunk compression: none or zstd")
      ("level", po::value(&ingest.zstd_level)->default_value(3), "zstd level")
      ("memory-budget", po::value(&budget)->default_value("2G"), "memory the ingest may use (e.g. 512M, 2G)")
      ("threads", po::value(&ingest.threads)->default_value(0), "threads (0 = all cores)")
      ("partitions", po::value(&ingest.partitions)->default_value(1), "span-space partitions p (MPI ranks); 1 = a plain store")
      ("partition-dirs", po::value(&partition_dirs), "p comma-separated partition directories (relative to the store or absolute; default STORE/part-NNN)")
      ("json", po::bool_switch(&json), "print the result as one JSON object");
  po::variables_map vm;
  bool help = false;
  if (!ParseCommandLine("ingest", options, args, ctx, &vm, &help)) return 2;
  if (help) return 0;

  auto spec = MakeSourceSpec(source_args);
  if (!spec.ok()) return ReportError("ingest", spec.status(), ctx);
  auto compression = ParseCompression(compress);
  if (!compression) return ReportError("ingest", Status::InvalidArgument("--compress '" + compress + "': expected none or zstd"), ctx);
  ingest.compression = *compression;
  auto bytes = ParseByteSize("memory-budget", budget);
  if (!bytes.ok()) return ReportError("ingest", bytes.status(), ctx);
  ingest.memory_budget = *bytes;

  auto source = OpenVolumeSource(ctx.fs, *spec);
  if (!source.ok()) return ReportError("ingest", source.status(), ctx);
  if (!partition_dirs.empty()) ingest.partition_dirs = SplitList(partition_dirs);
  auto opened = Store::Create(store, ctx.fs);
  if (!opened.ok()) return ReportError("ingest", opened.status(), ctx);
  TerminalProgress progress(ctx.out, ctx.interactive, "ingest t=" + std::to_string(timestep));
  auto result = (*opened)->Ingest(timestep, source->get(), ingest, &progress);
  progress.Finish();
  if (!result.ok()) return ReportError("ingest", result.status(), ctx);

  const TimeStepStats& s = result->entry.stats;
  const double mbps = result->seconds > 0 ? static_cast<double>(result->input_bytes) / 1e6 / result->seconds : 0;
  if (json) {
    nlohmann::json j = {{"timestep", timestep},
                        {"store", store},
                        {"input", (*source)->Describe()},
                        {"input_bytes", result->input_bytes},
                        {"metacells", s.metacells},
                        {"index_bytes", s.index_bytes},
                        {"data_bytes", s.data_bytes},
                        {"external", result->external},
                        {"buckets", result->buckets},
                        {"seconds", result->seconds},
                        {"input_mb_per_s", mbps},
                        {"partitions", ingest.partitions}};
    if (ingest.partitions > 1) j["partition_metacells"] = result->partition_metacells;
    ctx.out << j.dump() << "\n";
  } else {
    ctx.out << "ingested " << (*source)->Describe() << " as time step " << timestep << " of " << store << ": "
            << s.metacells << " metacells, index " << FormatBytes(s.index_bytes) << ", data "
            << FormatBytes(s.data_bytes) << " in " << FormatSeconds(result->seconds) << " ("
            << FormatFixed(mbps, 0) << " MB/s of input" << (result->external ? ", external sort" : "") << ")";
    if (ingest.partitions > 1) ctx.out << " in " << ingest.partitions << " partitions";
    ctx.out << "\n";
  }
  return 0;
}

}  // namespace voxstore::tools
