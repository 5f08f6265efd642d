#include "storage/base/endian.h"

#include <algorithm>

namespace voxstore {

void SwapBytesInPlace(void* data, size_t count, size_t elem_size) {
  auto* p = static_cast<unsigned char*>(data);
  for (size_t i = 0; i < count; ++i, p += elem_size) std::reverse(p, p + elem_size);
}

}  // namespace voxstore
