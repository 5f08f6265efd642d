// Shared by the targets of the volume formats that carry a header (NRRD, MetaImage, NIfTI, TIFF): open the input
// as the command line's OpenVolumeSource does, then read it slice by slice as an ingest would.
#pragma once

#include <algorithm>
#include <string>
#include <string_view>
#include <vector>

#include "tests/fuzz/fuzz_support.h"
#include "voxstore/volume_source.h"

namespace voxstore::fuzz {

// `path` of `fs`: its extension picks the format. Reads at most kMaxDecodedBytes of samples in increasing z,
// then the first slice again (an ingest's second pass: a compressed stream restarts).
inline void OpenAndReadVolume(FileSystem* fs, const std::string& path) {
  auto source = OpenVolumeSource(fs, SourceSpec{.path = path});
  if (!source.ok()) return;
  const VolumeInfo& info = (*source)->info();
  if (info.SliceBytes() <= 0 || info.SliceBytes() > kMaxDecodedBytes) return;
  std::vector<char> slice(static_cast<size_t>(info.SliceBytes()));
  const int64_t slices = std::min(info.dims.z, kMaxDecodedBytes / info.SliceBytes());
  for (int64_t z = 0; z < slices; ++z) {
    if (!(*source)->ReadSlices(z, 1, slice.data()).ok()) return;
  }
  (void)(*source)->ReadSlices(0, 1, slice.data());
  (void)(*source)->Describe();
}

// The same for `bytes` as the file `path` of a fresh in-memory file system.
inline void OpenAndReadVolume(const std::string& path, std::string_view bytes) {
  std::unique_ptr<FileSystem> fs = FileSystemWith(path, bytes);
  OpenAndReadVolume(fs.get(), path);
}

}  // namespace voxstore::fuzz
