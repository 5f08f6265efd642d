// The voxstore command line: a thin main() over a table of subcommands (STYLE.md, practice 12).
//
// Each subcommand lives in tools/<name>_command.cc and is a function from its arguments and a
// CommandContext to an exit status, so tests can run it with an in-memory file system and string
// streams. Subcommands print errors as one line "voxstore <name>: <message>" on ctx.err.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include <boost/program_options.hpp>

#include "voxstore/status.h"
#include "voxstore/file_system.h"

namespace voxstore::tools {

struct CommandContext {
  FileSystem* fs;
  std::ostream& out;
  std::ostream& err;
  bool interactive = false;  // stdout is a terminal: draw progress bars
};

using CommandFn = int (*)(const std::vector<std::string>& args, CommandContext& ctx);

struct Command {
  const char* name;
  const char* summary;
  CommandFn run;
};

// The table main() dispatches on, in the order `voxstore --help` lists them.
const std::vector<Command>& Commands();

// Runs `voxstore <args...>` (args[0] is the subcommand). Returns the exit status.
int RunVoxstore(const std::vector<std::string>& args, CommandContext& ctx);

// Parses args with `options`; on failure prints "voxstore <command>: <why>" and returns false.
// With --help prints usage to ctx.out, sets *help and returns true.
bool ParseCommandLine(const std::string& command, const boost::program_options::options_description& options,
                      const std::vector<std::string>& args, CommandContext& ctx,
                      boost::program_options::variables_map* vm, bool* help);

// Prints "voxstore <command>: <status message>" on ctx.err and returns the exit status for it (1).
int ReportError(const std::string& command, const Status& status, CommandContext& ctx);

}  // namespace voxstore::tools
