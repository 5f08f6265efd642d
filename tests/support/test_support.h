// Helpers shared by the test suites: scratch directories, the shared data folder, the binary.
#pragma once

#include <optional>
#include <string>

namespace voxstore::testing {

// A fresh directory under the system temp dir, removed (recursively) on destruction.
class ScratchDir {
 public:
  ScratchDir();
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::string& path() const { return path_; }
  std::string File(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

// The folder of real volumes ($VOXSTORE_SHARED_DATA, by default ../shared/data beside the
// checkout), or nullopt when it is not there. Tests that need it
// call GTEST_SKIP() with a message when this is empty.
std::optional<std::string> SharedDataDir();

// Path of the built `voxstore` binary ($VOXSTORE_BINARY, by default the one this build made).
std::string VoxstoreBinary();

// Runs a shell command; returns its exit status and captures stdout+stderr into *output.
int RunCommand(const std::string& command, std::string* output);

}  // namespace voxstore::testing
