#include "storage/base/checksum.h"

#include <xxhash.h>

namespace voxstore {

uint64_t Checksum64(const void* data, size_t n) { return XXH3_64bits(data, n); }

}  // namespace voxstore
