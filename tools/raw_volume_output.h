// Writing a VolumeSource out as files other tools read: raw samples (x fastest, then y, then z;
// little endian) and a detached NRRD header naming them. `synth` writes generated volumes this way
// and `extract` the boxes it reads back from a store.
// Thread safety: plain functions; the source is read by the calling thread only.
#pragma once

#include <string>

#include "voxstore/progress.h"
#include "voxstore/status.h"
#include "voxstore/file_system.h"
#include "voxstore/volume_source.h"

namespace voxstore::tools {

// "a/b/c.raw" → "c.raw".
std::string BaseName(const std::string& path);

// A detached NRRD header for `source`'s samples in `data_file` (a name relative to the header):
// type, sizes, the source's spacing, little-endian raw encoding.
std::string NrrdHeader(const VolumeSource& source, const std::string& data_file);

// Streams the whole of `source` into `path` 64 MiB slab by slab, through path.tmp, a sync and a
// rename, so a failed or killed write never leaves a partial file under the final name (the
// temporary file is removed on failure). Progress counts bytes.
Status WriteRawVolume(FileSystem* fs, VolumeSource* source, const std::string& path, Progress* progress);

}  // namespace voxstore::tools
