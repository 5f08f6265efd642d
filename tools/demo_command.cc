// voxstore demo: a tour of what works, on a small generated time-varying rmi volume.
// It runs the other subcommands in-process, exactly as a user would type them, and prints each
// command line before its output, so the tour doubles as documentation.
#include <cstdlib>
#include <filesystem>
#include <ostream>
#include <sstream>

#include "tools/command.h"

namespace voxstore::tools {
namespace {

namespace po = boost::program_options;

std::string DefaultDemoDir() {
  return (std::filesystem::temp_directory_path() / "voxstore-demo").string();
}

// Runs one `voxstore ...` line, echoing it; returns its exit status.
int Step(const std::vector<std::string>& args, CommandContext& ctx) {
  ctx.out << "\n$ voxstore";
  for (const auto& a : args) ctx.out << " " << a;
  ctx.out << "\n";
  return RunVoxstore(args, ctx);
}

}  // namespace

int RunDemo(const std::vector<std::string>& args, CommandContext& ctx) {
  po::options_description options("demo options");
  std::string dir, dims;
  int steps = 0;
  options.add_options()
      ("dir", po::value(&dir)->default_value(DefaultDemoDir()), "directory for everything the demo writes")
      ("dims", po::value(&dims)->default_value("128,128,120"), "grid of the generated volume")
      ("timesteps", po::value(&steps)->default_value(3), "number of time steps to generate");
  po::variables_map vm;
  bool help = false;
  if (!ParseCommandLine("demo", options, args, ctx, &vm, &help)) return 2;
  if (help) return 0;
  if (steps < 1) return ReportError("demo", Status::InvalidArgument("--timesteps must be at least 1"), ctx);

  const Status made = ctx.fs->CreateDirs(dir);
  if (!made.ok()) return ReportError("demo", made, ctx);
  ctx.out << "voxstore demo: writing into " << dir << "\n";
  const std::string raw = JoinPath(dir, "rmi.raw");
  const std::string store = JoinPath(dir, "store");
  char step_name[32];
  std::vector<std::vector<std::string>> tour = {
      {"synth", "--kind", "rmi", "--dims", dims, "--type", "uint8", "--seed", "7", "--timesteps",
       "0:" + std::to_string(steps - 1), "--out", raw},
  };
  for (int t = 0; t < steps; ++t) {
    std::snprintf(step_name, sizeof step_name, "rmi_t%04d.nhdr", t);
    tour.push_back({"ingest", "--input", JoinPath(dir, step_name), "--store", store, "--timestep", std::to_string(t)});
  }
  tour.push_back({"info", "--store", store, "--verify"});
  tour.push_back({"query", "--store", store, "--timestep", "0:" + std::to_string(steps - 1), "--iso", "64:192:64", "--stats"});
  tour.push_back({"query", "--store", store, "--timestep", std::to_string(steps - 1), "--iso", "128", "--out",
                  JoinPath(dir, "rmi_iso128.ply")});
  tour.push_back({"render", "--store", store, "--timestep", std::to_string(steps - 1), "--mode", "iso", "--iso", "128",
                  "--view", "far", "--phi", "60", "--theta", "30", "--size", "512x512", "--out",
                  JoinPath(dir, "rmi_iso128.png"), "--stats"});
  tour.push_back({"render", "--store", store, "--timestep", std::to_string(steps - 1), "--mode", "dvr", "--tf",
                  "preset:rmi", "--view", "far", "--phi", "60", "--theta", "30", "--size", "512x512", "--out",
                  JoinPath(dir, "rmi_dvr.png"), "--stats"});
  for (const auto& step : tour) {
    if (const int rc = Step(step, ctx); rc != 0) return rc;
  }
  ctx.out << "\nvoxstore demo: done; everything above is in " << dir << "\n";
  return 0;
}

}  // namespace voxstore::tools
