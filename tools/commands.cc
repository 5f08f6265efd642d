// The subcommand table. Each Run* function is defined in tools/<name>_command.cc.
#include "tools/command.h"

namespace voxstore::tools {


const std::vector<Command>& Commands() {
  static const std::vector<Command> commands = {
  };
  return commands;
}

}  // namespace voxstore::tools
