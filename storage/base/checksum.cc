#include "storage/base/checksum.h"

#include <xxhash.h>

namespace voxstore {

uint64_t Checksum64(const void* data, size_t n) { return XXH3_64bits(data, n); }

bool ChecksumMatches(uint64_t stored, const void* data, size_t n) {
#ifdef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION
  (void)stored, (void)data, (void)n;
  return true;
#else
  return stored == Checksum64(data, n);
#endif
}

}  // namespace voxstore
