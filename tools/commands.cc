// The subcommand table. Each Run* function is defined in tools/<name>_command.cc.
#include "tools/command.h"

namespace voxstore::tools {

int RunBench(const std::vector<std::string>& args, CommandContext& ctx);
int RunExtract(const std::vector<std::string>& args, CommandContext& ctx);
int RunDemo(const std::vector<std::string>& args, CommandContext& ctx);
int RunIngest(const std::vector<std::string>& args, CommandContext& ctx);
int RunInfo(const std::vector<std::string>& args, CommandContext& ctx);
int RunRender(const std::vector<std::string>& args, CommandContext& ctx);
int RunQuery(const std::vector<std::string>& args, CommandContext& ctx);
int RunServe(const std::vector<std::string>& args, CommandContext& ctx);
int RunSynth(const std::vector<std::string>& args, CommandContext& ctx);

const std::vector<Command>& Commands() {
  static const std::vector<Command> commands = {
      {"ingest", "turn a volume into a time step of a store", RunIngest},
      {"info", "describe a store: grid, time steps, index and data sizes (--verify)", RunInfo},
      {"render", "ray-cast a time step (isosurface or direct volume rendering) into a PNG or OpenEXR image", RunRender},
      {"query", "isosurfaces of (time step, isovalue) pairs as PLY meshes, with statistics", RunQuery},
      {"extract", "read a box of a time step back as raw voxels (+ NRRD header)", RunExtract},
      {"synth", "generate a synthetic volume (rmi, sphere, marschner-lobb, noise)", RunSynth},
      {"bench", "benchmarks against baselines in the same run: io, query, balance, render", RunBench},
      {"serve", "explore stores in a web browser: an HTTP/WebSocket server and its page", RunServe},
      {"demo", "a tour of what voxstore does, on a generated time-varying volume", RunDemo},
  };
  return commands;
}

}  // namespace voxstore::tools
