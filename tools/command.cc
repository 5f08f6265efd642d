#include "tools/command.h"

#include <ostream>

namespace voxstore::tools {

namespace po = boost::program_options;

int RunVoxstore(const std::vector<std::string>& args, CommandContext& ctx) {
  auto usage = [&](std::ostream& os) {
    os << "usage: voxstore <command> [options]   (voxstore <command> --help for its options)\n\n";
    for (const Command& c : Commands()) os << "  " << c.name << std::string(10 - std::string(c.name).size(), ' ') << c.summary << "\n";
  };
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    usage(args.empty() ? ctx.err : ctx.out);
    return args.empty() ? 2 : 0;
  }
  for (const Command& c : Commands()) {
    if (args[0] == c.name) return c.run(std::vector<std::string>(args.begin() + 1, args.end()), ctx);
  }
  ctx.err << "voxstore: unknown command '" << args[0] << "' (expected one of:";
  for (const Command& c : Commands()) ctx.err << " " << c.name;
  ctx.err << ")\n";
  return 2;
}

bool ParseCommandLine(const std::string& command, const po::options_description& options,
                      const std::vector<std::string>& args, CommandContext& ctx, po::variables_map* vm,
                      bool* help) {
  po::options_description all = options;
  all.add_options()("help,h", "show this help");
  *help = false;
  try {
    po::store(po::command_line_parser(args).options(all).run(), *vm);
    if (vm->count("help")) {
      ctx.out << "usage: voxstore " << command << " [options]\n" << all;
      *help = true;
      return true;
    }
    po::notify(*vm);
  } catch (const po::error& e) {
    ctx.err << "voxstore " << command << ": " << e.what() << "\n";
    return false;
  }
  return true;
}

int ReportError(const std::string& command, const Status& status, CommandContext& ctx) {
  ctx.err << "voxstore " << command << ": " << status.message() << "\n";
  return 1;
}

}  // namespace voxstore::tools
