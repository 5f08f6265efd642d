// The `voxstore bench` workloads (STYLE.md, practice 11): each measures ours against a baseline in
// the same process and prints medians and their ratio, as text or as one JSON object per pair:
//   {"name":…, "baseline":…, "ours":…, "unit":…, "ratio":…}
#pragma once

#include <string>
#include <vector>

#include "tools/command.h"

namespace voxstore::tools {

struct BenchPair {
  std::string name;
  double baseline = 0, ours = 0;
  std::string unit;
  bool higher_is_better = true;  // ratio = ours / baseline when true, baseline / ours otherwise
};

// Prints a pair (with --json as one object per line).
void PrintBenchPair(const BenchPair& pair, bool json, CommandContext& ctx);
// The median of `values` (REQUIRES: not empty).
double Median(std::vector<double> values);

int RunBenchIo(const std::vector<std::string>& args, CommandContext& ctx);
int RunBenchQuery(const std::vector<std::string>& args, CommandContext& ctx);
int RunBenchBalance(const std::vector<std::string>& args, CommandContext& ctx);
int RunBenchRender(const std::vector<std::string>& args, CommandContext& ctx);

}  // namespace voxstore::tools
