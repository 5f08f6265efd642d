// The renderer's image files beyond voxstore/image.h: OpenEXR with a choice of pixel type, and
// reading OpenEXR back (tests and tools compare images through it).
// Thread safety: reentrant.
#pragma once

#include <string>

#include "voxstore/file_system.h"
#include "voxstore/image.h"
#include "voxstore/status.h"

namespace voxstore::render {

enum class ExrPixelType { kHalf, kFloat };

Status WriteExr(FileSystem* fs, const std::string& path, const Image& image, ExrPixelType type);
// Reads an OpenEXR file with R, G, B, A and Z channels (as WriteExr writes them).
Result<Image> ReadExr(FileSystem* fs, const std::string& path);

}  // namespace voxstore::render
