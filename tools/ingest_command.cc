// voxstore ingest: turn a volume into a time step of a store (index/step/time_step_ingest.h).
#include <nlohmann/json.hpp>
#include <ostream>

#include "index/step/time_step_ingest.h"
#include "tools/cli_values.h"
#include "tools/command.h"
#include "tools/format.h"
#include "tools/source_options.h"
#include "tools/terminal_progress.h"

namespace voxstore::tools {

namespace po = boost::program_options;

int RunIngest(const std::vector<std::string>& args, CommandContext& ctx) {
  po::options_description options("ingest options");
  SourceArgs source_args;
  AddSourceOptions(&options, &source_args);
  std::string store, compress, budget;
  int64_t timestep = 0;
  index::IngestOptions ingest;
  bool json = false, no_blocks = false;
  options.add_options()
      ("store", po::value(&store)->required(), "store directory (created when missing)")
      ("timestep", po::value(&timestep)->default_value(0), "time step to add or replace")
      ("metacell-size", po::value(&ingest.metacell_size)->default_value(8), "metacell size m: 4, 8 or 16")
      ("compress", po::value(&compress)->default_value("none"), "chunk compression: none or zstd")
      ("level", po::value(&ingest.zstd_level)->default_value(3), "zstd level")
      ("memory-budget", po::value(&budget)->default_value("2G"), "memory the ingest may use (e.g. 512M, 2G)")
      ("threads", po::value(&ingest.threads)->default_value(0), "threads (0 = all cores)")
      ("no-blocks", po::bool_switch(&no_blocks), "skip the renderer's block files (queries only)")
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
  ingest.blocks = !no_blocks;

  auto source = OpenVolumeSource(ctx.fs, *spec);
  if (!source.ok()) return ReportError("ingest", source.status(), ctx);
  TerminalProgress progress(ctx.out, ctx.interactive, "ingest t=" + std::to_string(timestep));
  auto result = index::IngestTimeStep(ctx.fs, store, timestep, source->get(), ingest, &progress);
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
                        {"input_mb_per_s", mbps}};
    ctx.out << j.dump() << "\n";
  } else {
    ctx.out << "ingested " << (*source)->Describe() << " as time step " << timestep << " of " << store << ": "
            << s.metacells << " metacells, index " << FormatBytes(s.index_bytes) << ", data "
            << FormatBytes(s.data_bytes) << " in " << FormatSeconds(result->seconds) << " ("
            << FormatFixed(mbps, 0) << " MB/s of input" << (result->external ? ", external sort" : "") << ")\n";
  }
  return 0;
}

}  // namespace voxstore::tools
