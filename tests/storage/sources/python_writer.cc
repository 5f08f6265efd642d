#include "tests/storage/sources/python_writer.h"

#include <map>

#include "tests/support/test_support.h"

namespace voxstore::testing {

bool PythonHasModule(const std::string& module) {
  static std::map<std::string, bool> known;
  auto it = known.find(module);
  if (it != known.end()) return it->second;
  std::string output;
  const bool has = RunCommand("/usr/bin/python3 -c 'import " + module + "'", &output) == 0;
  known[module] = has;
  return has;
}

std::string ShellQuote(const std::string& text) {
  std::string quoted;
  quoted.append(1, '\'').append(text).append(1, '\'');
  return quoted;
}

::testing::AssertionResult RunPythonWriter(const std::string& script, const std::string& args) {
  const std::string command =
      "/usr/bin/python3 " + ShellQuote(std::string(VOXSTORE_SOURCES_TEST_DIR) + "/" + script) + " " + args;
  std::string output;
  const int rc = RunCommand(command, &output);
  if (rc == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << command << " exited " << rc << ": " << output;
}

}  // namespace voxstore::testing
