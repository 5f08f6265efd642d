// Checksum: the 64-bit checksum every stored chunk carries (XXH3-64 from Debian's libxxhash).
// Pure function; thread-safe.
#pragma once

#include <cstddef>
#include <cstdint>

namespace voxstore {

uint64_t Checksum64(const void* data, size_t n);

// Whether `stored` is the Checksum64 of the n bytes at data: what every reader verifies. A fuzz build
// (FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION, libFuzzer's convention) accepts any value, so that the
// fuzzers reach the parsing behind each check; never defined in a build that reads real stores.
bool ChecksumMatches(uint64_t stored, const void* data, size_t n);

}  // namespace voxstore
