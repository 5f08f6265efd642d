// voxstore bench balance: the load balance of span-space striping (dissertation §4.4.2, Tables 4.2
// and 4.3) without running MPI. For every time step of a store and p = 2, 4, 8, 16 the step's
// stored metacells are striped over p partitions in memory (index/partition/span_space_striping.h)
// and, per isovalue, the active metacells N*, the average N*/p, the most and fewest active per
// partition and their difference are set against the lemma's bound 2·sqrt(N/p).
//
// The compact interval tree keeps no per-metacell vmin (index/compact_interval_tree.h), so the
// intervals come from the record headers of the brick files: one sequential read per step (and per
// partition of a partitioned store, whose partitions together hold the step), no triangulation.
#include <algorithm>
#include <limits>
#include <nlohmann/json.hpp>
#include <ostream>

#include "index/partition/span_space_striping.h"
#include "index/store/store_step.h"
#include "storage/metacell/metacell_record.h"
#include "tools/bench_command.h"
#include "tools/cli_values.h"
#include "tools/format.h"

namespace voxstore::tools {
namespace {

namespace po = boost::program_options;

constexpr int kPartitionCounts[] = {2, 4, 8, 16};
constexpr int kDefaultIsovalues = 11;  // as many as the dissertation's tables

// The intervals of every stored metacell of `timestep`, over all partitions.
Result<std::vector<MetacellInterval>> StepIntervals(const Store& store, int64_t timestep) {
  std::vector<MetacellInterval> out;
  VOXSTORE_ASSIGN_OR_RETURN(std::shared_ptr<const Step> opened, store.OpenStep(timestep));
  const index::StoreStep& step = index::AsStoreStep(*opened);
  for (int r = 0; r < step.partitions(); ++r) {
    VOXSTORE_ASSIGN_OR_RETURN(const index::TimeStep* part, step.Partition(r));
    const size_t rb = part->bricks->record_bytes();
    VOXSTORE_RETURN_IF_ERROR(part->bricks->ReadRecords(0, part->bricks->record_count(), [&](const char* records, size_t n) {
      for (size_t i = 0; i < n; ++i) out.push_back(RecordInterval(records + i * rb, part->type));
      return Status::Ok();
    }));
  }
  return out;
}

// kDefaultIsovalues values spread over the intervals' range (centred in equal slices; whole numbers
// for integer samples).
std::vector<double> DefaultIsovalues(const std::vector<MetacellInterval>& intervals, ScalarType type) {
  if (intervals.empty()) return {};
  double lo = std::numeric_limits<double>::max(), hi = std::numeric_limits<double>::lowest();
  for (const auto& iv : intervals) {
    lo = std::min(lo, iv.vmin);
    hi = std::max(hi, iv.vmax);
  }
  std::vector<double> out;
  for (int k = 0; k < kDefaultIsovalues; ++k) {
    double v = lo + (hi - lo) * (k + 0.5) / kDefaultIsovalues;
    if (type != ScalarType::kFloat32) v = std::max(lo + 1, std::round(v));
    if (out.empty() || v != out.back()) out.push_back(v);
  }
  return out;
}

}  // namespace

int RunBenchBalance(const std::vector<std::string>& args, CommandContext& ctx) {
  po::options_description options("bench balance options");
  std::string store, isos, timesteps;
  bool json = false;
  options.add_options()
      ("store", po::value(&store)->required(), "store directory (plain or partitioned)")
      ("timestep", po::value(&timesteps), "time step T or range A:B (default: every step)")
      ("iso", po::value(&isos), "isovalues: a list a,b,c or a sweep A:B:STEP (default: 11 across each step's range)")
      ("json", po::bool_switch(&json), "print one JSON object per (time step, p, isovalue)");
  po::variables_map vm;
  bool help = false;
  if (!ParseCommandLine("bench balance", options, args, ctx, &vm, &help)) return 2;
  if (help) return 0;
  std::vector<double> sweep;
  if (!isos.empty()) {
    auto parsed = ParseValueSweep("iso", isos);
    if (!parsed.ok()) return ReportError("bench balance", parsed.status(), ctx);
    sweep = *parsed;
  }
  auto opened = Store::Open(store, ctx.fs);
  if (!opened.ok()) return ReportError("bench balance", opened.status(), ctx);
  auto description = (*opened)->Describe();
  if (!description.ok()) return ReportError("bench balance", description.status(), ctx);
  auto listed = (*opened)->Timesteps();
  if (!listed.ok()) return ReportError("bench balance", listed.status(), ctx);
  std::vector<int64_t> steps = *listed;
  if (!timesteps.empty()) {
    auto parsed = ParseIntRange("timestep", timesteps);
    if (!parsed.ok()) return ReportError("bench balance", parsed.status(), ctx);
    steps = *parsed;
  }
  const ScalarType type = description->volume.type;

  for (int64_t t : steps) {
    auto intervals = StepIntervals(**opened, t);
    if (!intervals.ok()) return ReportError("bench balance", intervals.status(), ctx);
    const std::vector<double> values = sweep.empty() ? DefaultIsovalues(*intervals, type) : sweep;
    const uint64_t n = intervals->size();
    if (!json) ctx.out << "store " << store << " t=" << t << ": N = " << n << " metacells\n";
    for (int p : kPartitionCounts) {
      const auto parts = index::StripeIntervals(*intervals, p);
      const double bound = index::BalanceBound(n, p);
      const uint64_t guaranteed = index::GuaranteedImbalance(index::PlanStriping(n, p));
      if (!json) {
        ctx.out << "  p=" << p << ": bound 2*sqrt(N/p) = " << FormatFixed(bound, 1) << " (guaranteed by the striping: "
                << guaranteed << ")\n"
                << "    iso  active N*  ave N*/p  max  min  max-min\n";
      }
      for (double iso : values) {
        const index::BalanceRow row = index::MeasureBalance(parts, iso);
        const bool ok = static_cast<double>(row.max_minus_min()) <= bound;
        const double average = static_cast<double>(row.active) / p;
        if (json) {
          ctx.out << nlohmann::json{{"name", "balance"}, {"timestep", t}, {"partitions", p}, {"iso", iso},
                                    {"metacells", n}, {"active", row.active}, {"average", average},
                                    {"max_active", row.max_active}, {"min_active", row.min_active},
                                    {"baseline", bound}, {"ours", row.max_minus_min()}, {"unit", "metacells"},
                                    {"ratio", row.max_minus_min() > 0 ? bound / row.max_minus_min() : 0.0},
                                    {"max_minus_min", row.max_minus_min()}, {"bound", bound},
                                    {"guaranteed", guaranteed}, {"ok", ok}}.dump()
                  << "\n";
        } else {
          ctx.out << "    " << iso << "  " << row.active << "  " << FormatFixed(average, 1) << "  " << row.max_active
                  << "  " << row.min_active << "  " << row.max_minus_min() << (ok ? "  ok" : "  VIOLATED") << "\n";
        }
      }
    }
  }
  return 0;
}

}  // namespace voxstore::tools
