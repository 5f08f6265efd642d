// Checksum: the 64-bit checksum every stored chunk carries (XXH3-64 from Debian's libxxhash).
// Pure function; thread-safe.
#pragma once

#include <cstddef>
#include <cstdint>

namespace voxstore {

uint64_t Checksum64(const void* data, size_t n);

}  // namespace voxstore
