// The subcommand table. Each Run* function is defined in tools/<name>_command.cc.
#include "tools/command.h"

namespace voxstore::tools {

int RunIngest(const std::vector<std::string>& args, CommandContext& ctx);
int RunInfo(const std::vector<std::string>& args, CommandContext& ctx);
int RunSynth(const std::vector<std::string>& args, CommandContext& ctx);

const std::vector<Command>& Commands() {
  static const std::vector<Command> commands = {
      {"ingest", "turn a volume into a time step of a store", RunIngest},
      {"info", "describe a store: grid, time steps, index and data sizes (--verify)", RunInfo},
      {"synth", "generate a synthetic volume (rmi, sphere, marschner-lobb, noise)", RunSynth},
  };
  return commands;
}

}  // namespace voxstore::tools
