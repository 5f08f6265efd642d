#include <unistd.h>

#include <iostream>

#include "tools/command.h"

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  voxstore::tools::CommandContext ctx{voxstore::DefaultFileSystem(), std::cout, std::cerr,
                                      isatty(STDOUT_FILENO) != 0};
  return voxstore::tools::RunVoxstore(args, ctx);
}
