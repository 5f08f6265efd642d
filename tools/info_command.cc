// voxstore info: the store inspector — grid, steps, Table 4.1's figures per step, --verify, and
// with --histogram each step's recorded value histogram (all bins in --json; 16 merged rows in text).
// A partitioned store also shows its partition directories and each partition's metacells per step;
// --verify then checks every partition (its ingest token and every checksum).
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>

#include "tools/command.h"
#include "tools/format.h"
#include "tools/info_json.h"
#include "voxstore/store.h"

namespace voxstore::tools {

namespace po = boost::program_options;

namespace {

// The histogram of a step as --json shows it; null when the step has none recorded.
Result<nlohmann::json> RecordedHistogramJson(const Store& store, int64_t timestep) {
  VOXSTORE_ASSIGN_OR_RETURN(auto step, store.OpenStep(timestep));
  auto h = step->Histogram();
  if (!h.ok()) {
    if (h.status().code() == Status::Code::kNotFound) return nlohmann::json(nullptr);
    return h.status();
  }
  return HistogramJson(*h);
}

// The histogram in a few lines: its bins merged into at most kRows rows of [lo, hi) and a bar.
void PrintHistogram(const nlohmann::json& h, std::ostream& out) {
  if (h.is_null()) {
    out << "    histogram: not recorded (written by an earlier voxstore; ingest the step again)\n";
    return;
  }
  constexpr size_t kRows = 16, kBar = 40;
  const auto counts = h["counts"].get<std::vector<uint64_t>>();
  const double lo = h["bin_lo"], width = h["bin_width"];
  out << "    histogram: " << counts.size() << " bins of width " << width << " from " << lo << "; min "
      << h["min"].get<double>() << ", max " << h["max"].get<double>() << "\n";
  const size_t per_row = (counts.size() + kRows - 1) / kRows;
  std::vector<uint64_t> rows;
  for (size_t i = 0; i < counts.size(); ++i) {
    if (i % per_row == 0) rows.push_back(0);
    rows.back() += counts[i];
  }
  const uint64_t peak = std::max<uint64_t>(1, *std::max_element(rows.begin(), rows.end()));
  for (size_t r = 0; r < rows.size(); ++r) {
    const double a = lo + static_cast<double>(r * per_row) * width;
    const double b = width > 0 ? lo + static_cast<double>(std::min(counts.size(), (r + 1) * per_row)) * width : lo;
    out << "      [" << a << ", " << b << ") " << rows[r] << " "
        << std::string(static_cast<size_t>(std::ceil(static_cast<double>(rows[r]) * kBar / peak)), '#') << "\n";
  }
}

std::string JoinNumbers(const std::vector<uint64_t>& values) {
  std::string out;
  for (size_t i = 0; i < values.size(); ++i) out += (i ? ", " : "") + std::to_string(values[i]);
  return out;
}

// What the ingest kept of the source beyond the grid: where it placed the voxels, and the rescale.
void PrintSourceMetadata(const VolumeInfo& volume, std::ostream& out) {
  if (volume.world) {
    const auto& a = volume.world->voxel_to_world;
    out << "world" << (volume.world->space.empty() ? "" : " (" + volume.world->space + ")")
        << ": voxel (i, j, k) at";
    for (int row = 0; row < 3; ++row) {
      out << (row == 0 ? " (" : ", ");
      const double* m = &a[static_cast<size_t>(row * 4)];
      out << m[0] << "i + " << m[1] << "j + " << m[2] << "k + " << m[3];
    }
    out << ")\n";
  }
  if (volume.rescale) {
    out << "rescaled at ingest: sample = " << volume.rescale->slope << " * stored + " << volume.rescale->intercept
        << "\n";
  }
}

}  // namespace

int RunInfo(const std::vector<std::string>& args, CommandContext& ctx) {
  po::options_description options("info options");
  std::string store;
  int64_t only = -1;
  bool json = false, verify = false, histogram = false;
  options.add_options()
      ("store", po::value(&store)->required(), "store directory")
      ("timestep", po::value(&only), "show only this time step")
      ("json", po::bool_switch(&json), "print one JSON object")
      ("verify", po::bool_switch(&verify), "re-read every chunk and index and check their checksums")
      ("histogram", po::bool_switch(&histogram), "show each step's value histogram (with --timestep: that step's)");
  po::variables_map vm;
  bool help = false;
  if (!ParseCommandLine("info", options, args, ctx, &vm, &help)) return 2;
  if (help) return 0;

  auto opened = Store::Open(store, ctx.fs);
  if (!opened.ok()) return ReportError("info", opened.status(), ctx);
  const std::optional<int64_t> selected = only >= 0 ? std::optional<int64_t>(only) : std::nullopt;
  if (verify) {
    if (Status s = (*opened)->Verify(selected); !s.ok()) return ReportError("info", s, ctx);
  }
  auto info = (*opened)->Info(selected);
  if (!info.ok()) return ReportError("info", info.status(), ctx);
  auto steps = (*opened)->Timesteps();
  if (!steps.ok()) return ReportError("info", steps.status(), ctx);
  const StoreDescription& d = info->description;
  const bool partitioned = info->partition_paths.size() > 1;
  std::vector<nlohmann::json> histograms;
  if (histogram) {
    for (const StepInfo& step : info->steps) {
      auto h = RecordedHistogramJson(**opened, step.entry.timestep);
      if (!h.ok()) return ReportError("info", h.status(), ctx);
      histograms.push_back(std::move(*h));
    }
  }
  if (json) {
    nlohmann::json j = StoreInfoJson(*info);
    if (verify) j["verified"] = true;
    for (size_t i = 0; i < info->steps.size(); ++i) {
      const StepInfo& step = info->steps[i];
      j["timesteps"].push_back(StepInfoJson(step, partitioned));
      if (histogram) j["timesteps"].back()["histogram"] = histograms[i];
    }
    ctx.out << j.dump() << "\n";
    return 0;
  }
  ctx.out << "store " << store << ": " << DimsToString(d.volume.dims) << " " << ScalarTypeName(d.volume.type)
          << ", spacing " << d.volume.spacing[0] << " " << d.volume.spacing[1] << " " << d.volume.spacing[2]
          << ", metacells of " << d.metacell_size << "^3 cells, compression " << CompressionName(d.compression) << ", "
          << steps->size() << " time step(s) (" << DescribeTimesteps(*steps) << ")\n";
  PrintSourceMetadata(d.volume, ctx.out);
  ctx.out << "catalog " << FormatBytes(info->catalog_bytes) << " + indexes of all steps " << FormatBytes(info->index_bytes)
          << "; the whole store " << FormatBytes(info->store_bytes) << " on disk\n";
  if (partitioned) {
    ctx.out << d.partitions << " partitions:";
    for (const std::string& path : info->partition_paths) ctx.out << " " << path;
    ctx.out << "\n";
  }
  for (size_t i = 0; i < info->steps.size(); ++i) {
    const StepInfo& step = info->steps[i];
    const TimeStepStats& s = step.entry.stats;
    ctx.out << "  t=" << step.entry.timestep << ": N=" << s.metacells << " metacells, " << s.distinct_intervals
            << " distinct intervals, n=" << s.distinct_endpoints << " endpoints; index " << FormatBytes(s.index_bytes)
            << " (standard interval tree " << FormatBytes(s.standard_index_bytes) << "), data "
            << FormatBytes(s.data_bytes) << " (records " << FormatBytes(s.raw_bytes) << ", ratio "
            << FormatFixed(s.data_bytes ? static_cast<double>(s.raw_bytes) / s.data_bytes : 1.0, 2) << ")\n";
    ctx.out << "    files:";
    for (const auto& [name, n] : step.file_bytes) ctx.out << " " << name << " " << FormatBytes(n);
    ctx.out << "; step " << FormatBytes(step.bytes) << "\n";
    if (partitioned) ctx.out << "    metacells per partition: " << JoinNumbers(step.partition_metacells) << "\n";
    if (histogram) PrintHistogram(histograms[i], ctx.out);
  }
  if (verify) {
    ctx.out << "verified: every chunk and index checksum matches"
            << (partitioned ? " in every partition, and their ingest tokens agree" : "") << "\n";
  }
  return 0;
}

}  // namespace voxstore::tools
