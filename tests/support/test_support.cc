#include "tests/support/test_support.h"

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sys/wait.h>

namespace voxstore::testing {

ScratchDir::ScratchDir() {
  std::string tmpl = (std::filesystem::temp_directory_path() / "voxstore-test-XXXXXX").string();
  path_ = mkdtemp(tmpl.data()) ? tmpl : std::string();
}

ScratchDir::~ScratchDir() {
  std::error_code ec;
  if (!path_.empty()) std::filesystem::remove_all(path_, ec);
}

std::optional<std::string> SharedDataDir() {
  const char* dir = std::getenv("VOXSTORE_SHARED_DATA");
  if (dir == nullptr) dir = VOXSTORE_DEFAULT_SHARED_DATA;
  if (!std::filesystem::exists(std::string(dir) + "/INDEX.md")) return std::nullopt;
  return std::string(dir);
}

std::string VoxstoreBinary() {
  const char* bin = std::getenv("VOXSTORE_BINARY");
  return bin ? bin : VOXSTORE_DEFAULT_BINARY;
}

int RunCommand(const std::string& command, std::string* output) {
  output->clear();
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return -1;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) output->append(buf.data(), n);
  const int status = pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace voxstore::testing
