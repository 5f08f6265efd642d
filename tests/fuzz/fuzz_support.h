// What every fuzz target shares: the input becomes a file of a fresh in-memory file system, so a
// target opens it with the same function the command line uses, and nothing touches the disk.
// A target's LLVMFuzzerTestOneInput returns 0 for every input: a malformed one must come back as a
// Status, and anything else (a crash, a sanitizer report, a leak) is the finding.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "voxstore/file_system.h"

namespace voxstore::fuzz {

inline std::string_view AsText(const uint8_t* data, size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// Writes `bytes` at `path` of `fs`, parent directories created; false when `fs` refuses the path.
inline bool WriteFile(FileSystem* fs, const std::string& path, std::string_view bytes) {
  if (ParentDir(path) != "." && !fs->CreateDirs(ParentDir(path)).ok()) return false;
  auto file = fs->NewWritableFile(path);
  return file.ok() && (*file)->Append(bytes.data(), bytes.size()).ok() && (*file)->Close().ok();
}

// A fresh in-memory file system holding one file, `path`, with the fuzz input. Traps when that
// fails, which would be a bug of the harness, not a finding.
inline std::unique_ptr<FileSystem> FileSystemWith(const std::string& path, std::string_view bytes) {
  std::unique_ptr<FileSystem> fs = NewMemoryFileSystem();
  if (!WriteFile(fs.get(), path, bytes)) __builtin_trap();
  return fs;
}

// The input cut at each '\0' into at most `parts` pieces, for targets that read several files (text
// formats hold no NUL, so the seeds join their files with one).
inline std::vector<std::string_view> SplitAtNul(std::string_view bytes, size_t parts) {
  std::vector<std::string_view> out;
  while (out.size() + 1 < parts) {
    const size_t nul = bytes.find('\0');
    if (nul == std::string_view::npos) break;
    out.push_back(bytes.substr(0, nul));
    bytes.remove_prefix(nul + 1);
  }
  out.push_back(bytes);
  return out;
}

// A bound on what a target decodes after opening an input, so that a header asking for gigabytes
// tests the reader's checks rather than the machine's memory.
inline constexpr int64_t kMaxDecodedBytes = int64_t{1} << 20;

}  // namespace voxstore::fuzz
