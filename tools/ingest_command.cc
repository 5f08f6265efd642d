// voxstore ingest: turn a volume into a time step of a store, or with --partitions p of a
// partitioned store (Store::Ingest, voxstore/store.h); with --timesteps, a whole time series
// (IngestSeries, tools/series_ingest.h).
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

#include "tools/cli_values.h"
#include "tools/command.h"
#include "tools/format.h"
#include "tools/series_ingest.h"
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

// --timesteps: every step of the series, one progress bar over all of them.
int RunSeriesIngest(const SourceSpec& spec, const std::string& timesteps, bool resume, const std::string& store,
                    const IngestOptions& ingest, bool json, CommandContext& ctx) {
  auto range = ParseTimeRange(timesteps);
  if (!range.ok()) return ReportError("ingest", range.status(), ctx);
  auto steps = ExpandTimeSeries(spec, *range);
  if (!steps.ok()) return ReportError("ingest", steps.status(), ctx);
  auto opened = Store::Create(store, ctx.fs);
  if (!opened.ok()) return ReportError("ingest", opened.status(), ctx);
  TerminalProgress progress(ctx.out, ctx.interactive, "ingest t=" + timesteps);
  auto series = IngestSeries(opened->get(), ctx.fs, *steps, ingest, resume, &progress);
  progress.Finish();
  if (!series.ok()) return ReportError("ingest", series.status(), ctx);

  std::vector<int64_t> ingested;
  uint64_t metacells = 0, index_bytes = 0, data_bytes = 0;
  nlohmann::json per_step = nlohmann::json::array();
  for (const SeriesStepResult& step : series->ingested) {
    const TimeStepStats& s = step.result.entry.stats;
    ingested.push_back(step.timestep);
    metacells += s.metacells;
    index_bytes += s.index_bytes;
    data_bytes += s.data_bytes;
    per_step.push_back({{"timestep", step.timestep},
                        {"input", step.input},
                        {"metacells", s.metacells},
                        {"index_bytes", s.index_bytes},
                        {"data_bytes", s.data_bytes},
                        {"seconds", step.result.seconds}});
  }
  const double mbps = series->seconds > 0 ? static_cast<double>(series->input_bytes) / 1e6 / series->seconds : 0;
  if (json) {
    nlohmann::json j = {{"store", store},           {"timesteps", ingested},
                        {"skipped", series->skipped}, {"input_bytes", series->input_bytes},
                        {"seconds", series->seconds}, {"input_mb_per_s", mbps},
                        {"steps", per_step}};
    ctx.out << j.dump() << "\n";
    return 0;
  }
  ctx.out << "ingested " << ingested.size() << " time steps (" << DescribeTimesteps(ingested) << ") of " << spec.path
          << " into " << store;
  if (!series->skipped.empty()) {
    ctx.out << ", skipped " << DescribeTimesteps(series->skipped) << " (already published)";
  }
  ctx.out << ": " << metacells << " metacells, index " << FormatBytes(index_bytes) << ", data "
          << FormatBytes(data_bytes) << " in " << FormatSeconds(series->seconds) << " (" << FormatFixed(mbps, 0)
          << " MB/s of input)\n";
  return 0;
}

}  // namespace

int RunIngest(const std::vector<std::string>& args, CommandContext& ctx) {
  po::options_description options("ingest options");
  SourceArgs source_args;
  AddSourceOptions(&options, &source_args);
  std::string store, compress, budget, partition_dirs;
  std::string timesteps;
  int64_t timestep = 0;
  IngestOptions ingest;
  bool json = false, resume = false;
  options.add_options()
      ("store", po::value(&store)->required(), "store directory (created when missing)")
      ("timestep", po::value(&timestep)->default_value(0), "time step to add or replace")
      ("timesteps", po::value(&timesteps),
       "a time series A:B (inclusive) or A:B:S (every S-th): with a printf pattern in --input "
       "(run/step_%04d.nhdr) step t reads the file for t, else t is volume t of a 4-D NIfTI/HDF5 --input; "
       "each step added or replaced, one progress bar")
      ("resume", po::bool_switch(&resume), "with --timesteps: skip the steps already published (go on after a stop)")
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
  spec->reader_memory = ReaderMemoryOfIngestBudget(ingest.memory_budget);

  if (!partition_dirs.empty()) ingest.partition_dirs = SplitList(partition_dirs);
  if (!timesteps.empty()) {
    for (const char* single : {"timestep", "volume"}) {
      if (!vm[single].defaulted()) {
        return ReportError("ingest", Status::InvalidArgument(std::string("--") + single + " and --timesteps: give one of them"), ctx);
      }
    }
    return RunSeriesIngest(*spec, timesteps, resume, store, ingest, json, ctx);
  }
  if (resume) return ReportError("ingest", Status::InvalidArgument("--resume: only with --timesteps"), ctx);

  auto source = OpenVolumeSource(ctx.fs, *spec);
  if (!source.ok()) return ReportError("ingest", source.status(), ctx);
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
