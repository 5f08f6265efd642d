// voxstore demo: a tour of what works, on a small generated time-varying rmi volume.
// It runs the other subcommands in-process, exactly as a user would type them, and prints each
// command line before its output, so the tour doubles as documentation. Its last step is cluster
// mode: when mpirun is on PATH and this binary is built with MPI, the last time step goes into a
// 2-partition store and this executable runs under `mpirun -np 2`; the union of the two mesh
// pieces must hold as many triangles as the single-process mesh of the same (t, λ).
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <ostream>
#include <sstream>
#include <thread>

#include "query/ply_reader.h"
#include "voxstore/camera.h"
#include "voxstore/store.h"
#include "tools/cluster/mpi_world.h"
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

// `word` as one shell word: unchanged when it holds only safe characters, else single-quoted.
std::string ShellWord(const std::string& word) {
  if (!word.empty() && word.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789"
                                              "_-+=.,:/@%") == std::string::npos) {
    return word;
  }
  std::string quoted = "'";
  for (char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

// Why the 2-rank run cannot happen here, or empty when it can.
std::string WhyNoMpirun() {
  if (!BuiltWithMpi()) return "this voxstore was built without MPI (VOXSTORE_WITH_MPI=OFF)";
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    if (!dir.empty() && access((dir + "/mpirun").c_str(), X_OK) == 0) return "";
  }
  return "mpirun is not on PATH (install Open MPI to see it)";
}

// Runs the shell command `line`, echoing it and copying its stdout and stderr to ctx.out.
int Shell(const std::string& line, CommandContext& ctx) {
  ctx.out << "\n$ " << line << "\n" << std::flush;
  FILE* pipe = popen((line + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return ReportError("demo", Status::IOError("cannot start: " + line), ctx);
  char buffer[4096];
  for (size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) ctx.out.write(buffer, static_cast<std::streamsize>(n));
  const int status = pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
}

// Triangles of the PLY mesh `path`.
Result<size_t> Triangles(FileSystem* fs, const std::string& path) {
  VOXSTORE_ASSIGN_OR_RETURN(const Mesh mesh, query::ReadPly(fs, path));
  return mesh.triangle_count();
}

// The cluster step: time step `t` of `raw_header` into a 2-partition store, then a 2-rank query of
// (t, 128) with the per-rank statistics and an image from the render step's view; its pieces must
// hold the triangles of the single-process mesh `single_mesh`.
int ClusterStep(const std::string& dir, const std::string& raw_header, int64_t t, const std::string& store,
                const std::string& single_mesh, CommandContext& ctx) {
  constexpr int kRanks = 2;
  if (const std::string why = WhyNoMpirun(); !why.empty()) {
    ctx.out << "\nvoxstore demo: skipping the " << kRanks << "-rank cluster run: " << why << "\n";
    return 0;
  }
  const std::string partitioned = JoinPath(dir, "store_2partitions");
  const std::string ts = std::to_string(t);
  if (const int rc = Step({"ingest", "--input", raw_header, "--store", partitioned, "--timestep", ts,
                           "--partitions", std::to_string(kRanks)}, ctx); rc != 0) {
    return rc;
  }
  auto opened = Store::Open(store, ctx.fs);
  if (!opened.ok()) return ReportError("demo", opened.status(), ctx);
  auto description = (*opened)->Describe();
  if (!description.ok()) return ReportError("demo", description.status(), ctx);
  const std::string camera_path = JoinPath(dir, "camera.json");
  const Camera camera =
      MakeViewCamera(ViewKind::kFar, 60, 30, description->volume.dims, 512, 512);
  if (Status s = WriteFileAtomically(ctx.fs, camera_path, CameraToJson(camera) + "\n"); !s.ok()) {
    return ReportError("demo", s, ctx);
  }
  ctx.out << "\nvoxstore demo: wrote " << camera_path << " (the render steps' view: far, phi 60, theta 30, 512x512)\n";

  std::error_code error;
  const std::string self = std::filesystem::read_symlink("/proc/self/exe", error).string();
  if (error) return ReportError("demo", Status::IOError("/proc/self/exe: cannot find this executable"), ctx);
  const std::string mesh = JoinPath(dir, "rmi_iso128_2ranks.ply");
  const std::string image = JoinPath(dir, "rmi_iso128_2ranks.png");
  // Large messages take Open MPI's copy-in/copy-out path, which works in containers that refuse
  // the ranks ptrace access to each other (CMA single copy).
  std::string line = "mpirun -np " + std::to_string(kRanks);
  if (std::thread::hardware_concurrency() < kRanks) line += " --oversubscribe";
  if (geteuid() == 0) line += " --allow-run-as-root";
  line += " --mca btl_vader_single_copy_mechanism none";
  const std::vector<std::string> query = {self, "query", "--store", partitioned, "--timestep", ts, "--iso", "128",
                                          "--out", mesh, "--stats", "--image", image, "--camera", camera_path};
  for (const std::string& word : query) line.append(" ").append(ShellWord(word));
  if (const int rc = Shell(line, ctx); rc != 0) {
    return ReportError("demo", Status::IOError("the " + std::to_string(kRanks) + "-rank query exited with status " +
                                                std::to_string(rc)), ctx);
  }

  size_t pieces = 0;
  ctx.out << "voxstore demo: the ranks wrote";
  for (int r = 0; r < kRanks; ++r) {
    const std::string piece = JoinPath(dir, "rmi_iso128_2ranks." + std::to_string(r) + ".ply");
    auto triangles = Triangles(ctx.fs, piece);
    if (!triangles.ok()) return ReportError("demo", triangles.status(), ctx);
    pieces += *triangles;
    ctx.out << " " << piece << " (" << *triangles << " triangles),";
  }
  ctx.out << " " << mesh << ".pieces.json and " << image << "\n";
  auto single = Triangles(ctx.fs, single_mesh);
  if (!single.ok()) return ReportError("demo", single.status(), ctx);
  ctx.out << "voxstore demo: the union of the pieces has " << pieces << " triangles, the single-process mesh "
          << single_mesh << " has " << *single << ": " << (pieces == *single ? "equal" : "DIFFERENT") << "\n";
  if (pieces != *single) {
    return ReportError("demo", Status::Corruption("the pieces of the 2-rank query hold " + std::to_string(pieces) +
                                                    " triangles, expected " + std::to_string(*single)), ctx);
  }
  return 0;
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
  const std::string mesh = JoinPath(dir, "rmi_iso128.ply");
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
  tour.push_back({"query", "--store", store, "--timestep", std::to_string(steps - 1), "--iso", "128", "--out", mesh});
  tour.push_back({"render", "--store", store, "--timestep", std::to_string(steps - 1), "--mode", "iso", "--iso", "128",
                  "--view", "far", "--phi", "60", "--theta", "30", "--size", "512x512", "--out",
                  JoinPath(dir, "rmi_iso128.png"), "--stats"});
  tour.push_back({"render", "--store", store, "--timestep", std::to_string(steps - 1), "--mode", "dvr", "--tf",
                  "preset:rmi", "--view", "far", "--phi", "60", "--theta", "30", "--size", "512x512", "--out",
                  JoinPath(dir, "rmi_dvr.png"), "--stats"});
  for (const auto& step : tour) {
    if (const int rc = Step(step, ctx); rc != 0) return rc;
  }
  if (const int rc = ClusterStep(dir, JoinPath(dir, step_name), steps - 1, store, mesh, ctx); rc != 0) return rc;
  ctx.out << "\nvoxstore demo: done; everything above is in " << dir << "\n"
          << "voxstore demo: explore the store in a web browser: voxstore serve --store " << store << "\n";
  return 0;
}

}  // namespace voxstore::tools
