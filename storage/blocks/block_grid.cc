#include "storage/blocks/block_grid.h"

#include <limits>
#include <string>

namespace voxstore {

Status BlockGrid::Validate(Dims dims, int b) {
  VOXSTORE_RETURN_IF_ERROR(ValidateDims(dims, "volume"));
  if (!IsValidBlockSize(b)) {
    return Status::InvalidArgument("block size " + std::to_string(b) + ": expected 4 or 8");
  }
  if (BlockGrid(dims, b).total() > std::numeric_limits<uint32_t>::max()) {
    return Status::InvalidArgument("volume " + DimsToString(dims) + ": more than 2^32 blocks of size " +
                                   std::to_string(b) + "; use a larger block size");
  }
  return Status::Ok();
}

}  // namespace voxstore
