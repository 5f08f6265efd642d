// Real `voxstore` processes for tests that run several at once or kill them (test_support's
// RunCommand runs one through a shell and waits).
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace voxstore::testing {

// Starts argv[0] with `args` (no shell), stdout and stderr going to the file `log`; returns its pid.
pid_t Spawn(const std::vector<std::string>& args, const std::string& log);

// Waits for a child; its exit status, or -N when signal N killed it.
int Wait(pid_t pid);

// Runs `args` to completion (Spawn + Wait); *output gets what it printed.
int Run(const std::vector<std::string>& args, const std::string& log, std::string* output);

// The whole file, or "" when it cannot be read.
std::string Slurp(const std::string& path);

}  // namespace voxstore::testing
