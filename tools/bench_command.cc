// voxstore bench <workload>: dispatch to the workloads of tools/bench_command.h.
#include "tools/bench_command.h"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <ostream>

#include "tools/format.h"

namespace voxstore::tools {

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

void PrintBenchPair(const BenchPair& p, bool json, CommandContext& ctx) {
  const double ratio = p.higher_is_better ? (p.baseline > 0 ? p.ours / p.baseline : 0)
                                          : (p.ours > 0 ? p.baseline / p.ours : 0);
  if (json) {
    ctx.out << nlohmann::json{{"name", p.name}, {"baseline", p.baseline}, {"ours", p.ours}, {"unit", p.unit},
                              {"ratio", ratio}}.dump()
            << "\n";
    return;
  }
  ctx.out << p.name << ": baseline " << FormatFixed(p.baseline, 3) << " " << p.unit << ", ours "
          << FormatFixed(p.ours, 3) << " " << p.unit << ", ratio " << FormatFixed(ratio, 2) << "x\n";
}

int RunBench(const std::vector<std::string>& args, CommandContext& ctx) {
  struct Workload {
    const char* name;
    const char* summary;
    CommandFn run;
  };
  static const Workload workloads[] = {
      {"io", "raw device read bandwidth vs cold-cache query retrieval bandwidth", RunBenchIo},
      {"query", "indexed queries vs a full marching-cubes scan of the same data in memory", RunBenchQuery},
      {"balance", "active metacells per partition for p = 2..16 vs the bound 2*sqrt(N/p) (Tables 4.2, 4.3)", RunBenchBalance},
      {"render", "hybrid iso ray casting vs the octree ray caster, six views, far and close (Tables 5.5, 5.6, 5.10)", RunBenchRender},
  };
  if (!args.empty()) {
    for (const auto& w : workloads) {
      if (args[0] == w.name) return w.run(std::vector<std::string>(args.begin() + 1, args.end()), ctx);
    }
  }
  const bool help = args.empty() || args[0] == "--help" || args[0] == "-h";
  std::ostream& os = help ? ctx.out : ctx.err;
  if (!help) os << "voxstore bench: unknown workload '" << args[0] << "'\n";
  os << "usage: voxstore bench <workload> [options]   (voxstore bench <workload> --help for its options)\n";
  for (const auto& w : workloads) os << "  " << w.name << std::string(8 - std::string(w.name).size(), ' ') << w.summary << "\n";
  return help ? 0 : 2;
}

}  // namespace voxstore::tools
