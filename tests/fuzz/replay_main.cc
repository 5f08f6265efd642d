// Replays corpora through one fuzz target without libFuzzer, so that a GCC test build runs every
// corpus too: each argument is an input file or a directory of them. Fails when it finds no input
// (a corpus that went missing must not pass silently); a reader's crash fails it by itself.
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "voxstore/file_system.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

int main(int argc, char** argv) {
  voxstore::FileSystem* fs = voxstore::DefaultFileSystem();
  std::vector<std::string> inputs;
  for (int i = 1; i < argc; ++i) {
    if (!fs->IsDirectory(argv[i])) {
      inputs.emplace_back(argv[i]);
      continue;
    }
    auto names = fs->ListDir(argv[i]);
    if (!names.ok()) {
      std::fprintf(stderr, "replay: %s\n", names.status().message().c_str());
      return 1;
    }
    for (const std::string& name : *names) inputs.push_back(voxstore::JoinPath(argv[i], name));
  }
  for (const std::string& path : inputs) {
    auto bytes = voxstore::ReadFileToString(fs, path);
    if (!bytes.ok()) {
      std::fprintf(stderr, "replay: %s\n", bytes.status().message().c_str());
      return 1;
    }
    LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(bytes->data()), bytes->size());
  }
  std::printf("replayed %zu inputs\n", inputs.size());
  return inputs.empty() ? 1 : 0;
}
