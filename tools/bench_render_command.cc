// voxstore bench render: the isosurface ray casting benchmarks of dissertation §5.6 on one stored
// time step, in one process — the six views (phi ∈ {15, 45, 75}, theta ∈ {22.5, 45}), far and close,
// per image size and thread count, the octree ray caster (k = 0) against the hybrid (--k), with
// an optional k sweep (Figure 5.4). Every view renders one untimed frame that pages its blocks in,
// then --repeats warm frames whose median seconds (Phase I + II) count; fps = views / Σ medians.
// Prints Tables 5.5/5.6 (traversal steps, fps, hybrid/octree), 5.10 (1 → N thread scaling, with
// the threads' busy balance) and the k sweep; every configuration must hit exactly the pixels the
// octree caster hits ("faster but different" is an error).
#include <algorithm>
#include <limits>
#include <map>
#include <ostream>
#include <sstream>
#include <tuple>
#include <vector>

#include "tools/bench_command.h"
#include "tools/cli_values.h"
#include "tools/format.h"
#include "tools/render_volume.h"
#include "tools/terminal_progress.h"
#include "voxstore/render.h"

namespace voxstore::tools {
namespace {

namespace po = boost::program_options;

constexpr double kPhis[] = {15, 45, 75};
constexpr double kThetas[] = {22.5, 45};
constexpr int kViews = 6;

// One measured configuration over the six views.
struct Measurement {
  double fps = 0;
  double steps = 0;    // traversal steps, mean over the views
  double balance = 0;  // mean over the views of (mean thread busy seconds / max thread busy seconds)
};

struct Key {
  int size, kind, k, threads;  // kind: index into the --views list
  auto operator<=>(const Key&) const = default;
};

class RenderBench {
 public:
  RenderBench(std::unique_ptr<Renderer> renderer, double iso, int repeats, Progress* progress)
      : renderer_(std::move(renderer)), iso_(iso), repeats_(repeats), progress_(progress) {}

  // Renders the six views of `kind` at size² with k and threads; the k = 0 run of a (size, kind)
  // is the reference whose hit pixels every other run must reproduce.
  Result<Measurement> Measure(ViewKind kind, int size, int k, int threads) {
    Measurement m;
    double seconds = 0;
    int view = 0;
    for (double phi : kPhis) {
      for (double theta : kThetas) {
        const Camera camera = MakeViewCamera(kind, phi, theta, renderer_->info().dims, size, size);
        std::vector<double> frame_seconds;
        Frame last;
        for (int r = 0; r <= repeats_; ++r) {
          VOXSTORE_ASSIGN_OR_RETURN(last, renderer_->RenderIsosurface(camera, {.iso = iso_, .k = k, .threads = threads}));
          if (r > 0) frame_seconds.push_back(last.stats.phase1_seconds + last.stats.phase2_seconds);
          progress_->Advance(1);
        }
        seconds += Median(frame_seconds);
        m.steps += static_cast<double>(last.stats.traversal_steps) / kViews;
        m.balance += Balance(last.stats) / kViews;
        VOXSTORE_RETURN_IF_ERROR(CheckHits(kind, size, view++, k, threads, last.image));
      }
    }
    m.fps = seconds > 0 ? kViews / seconds : 0;
    return m;
  }

 private:
  static double Balance(const FrameStats& s) {
    double sum = 0, most = 0;
    for (const auto& w : s.per_thread) {
      sum += w.phase1_seconds + w.phase2_seconds;
      most = std::max(most, w.phase1_seconds + w.phase2_seconds);
    }
    return most > 0 ? sum / static_cast<double>(s.per_thread.size()) / most : 1;
  }
  Status CheckHits(ViewKind kind, int size, int view, int k, int threads, const Image& image) {
    std::vector<bool> hits(image.depth.size());
    for (size_t i = 0; i < hits.size(); ++i) hits[i] = image.depth[i] < std::numeric_limits<float>::infinity();
    auto [it, first] = reference_.try_emplace({size, static_cast<int>(kind), view}, hits);
    if (first || it->second == hits) return Status::Ok();
    size_t differ = 0;
    for (size_t i = 0; i < hits.size(); ++i) differ += hits[i] != it->second[i];
    return Status::Corruption("view " + std::to_string(view) + " at " + std::to_string(size) + "², k " +
                              std::to_string(k) + ", " + std::to_string(threads) + " thread(s): " +
                              std::to_string(differ) + " pixels hit differently from the first run");
  }

  const std::unique_ptr<Renderer> renderer_;
  const double iso_;
  const int repeats_;
  Progress* progress_;
  std::map<std::tuple<int, int, int>, std::vector<bool>> reference_;  // (size, kind, view) → hits
};

Result<std::vector<int>> ParseIntList(const std::string& option, const std::string& text, int lowest) {
  std::vector<int> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    size_t used = 0;
    int v = 0;
    try {
      v = std::stoi(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || v < lowest) {
      return Status::InvalidArgument(option + " " + text + ": expected a list of integers >= " +
                                     std::to_string(lowest) + ", e.g. 1,2");
    }
    values.push_back(v);
  }
  if (values.empty()) return Status::InvalidArgument(option + ": expected at least one value");
  return values;
}

std::string Row(std::initializer_list<std::string> cells) {
  std::string row = "|";
  for (const std::string& c : cells) row += " " + c + " |";
  return row + "\n";
}

}  // namespace

int RunBenchRender(const std::vector<std::string>& args, CommandContext& ctx) {
  po::options_description options("bench render options");
  std::string store, sizes_text = "512,1024", threads_text = "1,2", ks_text, views_text = "far,close",
                     budget_text = "8G";
  int64_t timestep = 0;
  double iso = 0;
  int k = 22, repeats = 3;
  bool json = false;
  options.add_options()
      ("store", po::value(&store)->required(), "store directory")
      ("timestep", po::value(&timestep)->default_value(0), "time step")
      ("iso", po::value(&iso)->required(), "isovalue λ")
      ("sizes", po::value(&sizes_text)->default_value("512,1024"), "image sizes (square), e.g. 512,1024")
      ("threads", po::value(&threads_text)->default_value("1,2"), "thread counts; scaling is first → last")
      ("k", po::value(&k)->default_value(22), "the hybrid's list bound (against k = 0, the octree caster)")
      ("ks", po::value(&ks_text), "k sweep (Figure 5.4) at the last thread count, e.g. 4,22,64")
      ("views", po::value(&views_text)->default_value("far,close"), "view kinds: far, close or both")
      ("repeats", po::value(&repeats)->default_value(3), "timed warm frames per view (the median counts)")
      ("cache-budget", po::value(&budget_text)->default_value("8G"), "memory for the blocks (caches, memos and blocks in use)")
      ("json", po::bool_switch(&json), "print JSON pairs");
  po::variables_map vm;
  bool help = false;
  if (!ParseCommandLine("bench render", options, args, ctx, &vm, &help)) return 2;
  if (help) return 0;
  auto fail = [&](const Status& s) { return ReportError("bench render", s, ctx); };
  auto sizes = ParseIntList("--sizes", sizes_text, 8);
  if (!sizes.ok()) return fail(sizes.status());
  auto threads = ParseIntList("--threads", threads_text, 1);
  if (!threads.ok()) return fail(threads.status());
  std::vector<int> ks;
  if (!ks_text.empty()) {
    auto parsed = ParseIntList("--ks", ks_text, 1);
    if (!parsed.ok()) return fail(parsed.status());
    ks = *parsed;
  }
  if (k < 1) return fail(Status::InvalidArgument("--k " + std::to_string(k) + ": expected >= 1"));
  if (repeats < 1) return fail(Status::InvalidArgument("--repeats " + std::to_string(repeats) + ": expected >= 1"));
  std::vector<ViewKind> kinds;
  std::vector<std::string> kind_names;
  std::stringstream view_list(views_text);
  for (std::string name; std::getline(view_list, name, ',');) {
    auto kind = ParseViewKind(name);
    if (!kind.ok()) return fail(kind.status());
    kinds.push_back(*kind);
    kind_names.push_back(name);
  }
  auto budget = ParseByteSize("--cache-budget", budget_text);
  if (!budget.ok()) return fail(budget.status());
  auto step = OpenStoreStep(ctx.fs, store, timestep);
  if (!step.ok()) return fail(step.status());
  if (Status s = ValidateIsovalue(iso, (*step)->info().type); !s.ok()) return fail(s);
  auto renderer = Renderer::Open(*step, {.memory_budget = *budget});
  if (!renderer.ok()) return fail(renderer.status());

  // Octree and hybrid at every thread count, then the sweep's other ks at the last one.
  const int last_threads = threads->back();
  std::vector<Key> plan;
  for (int size : *sizes)
    for (int kind = 0; kind < static_cast<int>(kinds.size()); ++kind) {
      for (int t : *threads)
        for (int kk : {0, k}) plan.push_back({size, kind, kk, t});
      for (int kk : ks)
        if (kk != k) plan.push_back({size, kind, kk, last_threads});
    }
  TerminalProgress progress(ctx.out, ctx.interactive, "frames", "frames");
  progress.Start(plan.size() * kViews * static_cast<uint64_t>(1 + repeats));
  RenderBench bench(std::move(renderer).value(), iso, repeats, &progress);
  std::map<Key, Measurement> results;
  for (const Key& key : plan) {
    auto m = bench.Measure(kinds[key.kind], key.size, key.k, key.threads);
    if (!m.ok()) return fail(m.status());
    results[key] = *m;
  }
  progress.Finish();

  const std::string volume = DimsToString((*step)->info().dims);
  auto label = [&](const Key& key) {
    return std::to_string(key.size) + " " + kind_names[key.kind] + " threads=" + std::to_string(key.threads);
  };
  if (json) {
    for (const auto& [key, m] : results) {
      if (key.k != k) continue;
      const Measurement& octree = results[{key.size, key.kind, 0, key.threads}];
      PrintBenchPair({"iso fps " + label(key), octree.fps, m.fps, "fps"}, true, ctx);
      PrintBenchPair({"iso traversal steps " + label(key), octree.steps, m.steps, "steps", false}, true, ctx);
    }
    if (threads->size() > 1) {
      for (const auto& [key, m] : results) {
        if (key.k != k || key.threads != last_threads) continue;
        const Measurement& one = results[{key.size, key.kind, k, threads->front()}];
        PrintBenchPair({"iso hybrid fps " + std::to_string(key.size) + " " + kind_names[key.kind] + " threads " +
                            std::to_string(threads->front()) + "->" + std::to_string(last_threads),
                        one.fps, m.fps, "fps"},
                       true, ctx);
      }
    }
    for (const auto& [key, m] : results) {
      if (key.threads != last_threads || key.k == 0 || std::find(ks.begin(), ks.end(), key.k) == ks.end()) continue;
      PrintBenchPair({"iso fps k=" + std::to_string(key.k) + " " + label(key),
                      results[{key.size, key.kind, 0, last_threads}].fps, m.fps, "fps"},
                     true, ctx);
    }
    return 0;
  }

  std::ostream& out = ctx.out;
  out << "bench render: store " << store << " time step " << timestep << " (" << volume << "), iso "
      << FormatFixed(iso, 3) << ", six views, median of " << repeats << " warm frame(s)\n\n";
  out << "Tables 5.5/5.6: octree (k=0) vs hybrid (k=" << k << ")\n\n"
      << Row({"size", "view", "threads", "octree steps", "hybrid steps", "steps ratio", "fps octree", "fps hybrid",
              "ratio"})
      << "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [key, m] : results) {
    if (key.k != k) continue;
    const Measurement& o = results[{key.size, key.kind, 0, key.threads}];
    out << Row({std::to_string(key.size) + "²", kind_names[key.kind], std::to_string(key.threads),
                FormatFixed(o.steps, 0), FormatFixed(m.steps, 0), FormatFixed(m.steps > 0 ? o.steps / m.steps : 0, 2),
                FormatFixed(o.fps, 2), FormatFixed(m.fps, 2), FormatFixed(o.fps > 0 ? m.fps / o.fps : 0, 2)});
  }
  if (threads->size() > 1) {
    const int first = threads->front();
    out << "\nTable 5.10: hybrid (k=" << k << ") " << first << " → " << last_threads
        << " threads (balance: mean / max thread busy time)\n\n"
        << Row({"size", "view", "fps " + std::to_string(first), "fps " + std::to_string(last_threads), "speedup",
                "scaling", "balance " + std::to_string(last_threads)})
        << "|---|---|---|---|---|---|---|\n";
    for (const auto& [key, m] : results) {
      if (key.k != k || key.threads != last_threads) continue;
      const Measurement& one = results[{key.size, key.kind, k, first}];
      const double speedup = one.fps > 0 ? m.fps / one.fps : 0;
      out << Row({std::to_string(key.size) + "²", kind_names[key.kind], FormatFixed(one.fps, 2), FormatFixed(m.fps, 2),
                  FormatFixed(speedup, 2), FormatFixed(100.0 * speedup * first / last_threads, 0) + " %",
                  FormatFixed(100.0 * m.balance, 0) + " %"});
    }
  }
  if (!ks.empty()) {
    std::vector<int> sweep = {0};
    for (int kk : ks) sweep.push_back(kk);
    std::sort(sweep.begin(), sweep.end());
    sweep.erase(std::unique(sweep.begin(), sweep.end()), sweep.end());
    out << "\nFigure 5.4: fps over k, " << last_threads << " thread(s)\n\n";
    std::string header = "| size | view |", rule = "|---|---|";
    for (int kk : sweep) {
      header += " k=" + std::to_string(kk) + " |";
      rule += "---|";
    }
    out << header << "\n" << rule << "\n";
    for (int size : *sizes)
      for (int kind = 0; kind < static_cast<int>(kinds.size()); ++kind) {
        out << "| " << size << "² | " << kind_names[kind] << " |";
        for (int kk : sweep) out << " " << FormatFixed(results[{size, kind, kk, last_threads}].fps, 2) << " |";
        out << "\n";
      }
  }
  return 0;
}

}  // namespace voxstore::tools
