#include "storage/metacell/metacell_grid.h"

#include <limits>
#include <string>

namespace voxstore {

Status MetacellGrid::Validate(Dims dims, int m) {
  VOXSTORE_RETURN_IF_ERROR(ValidateDims(dims, "volume"));
  if (!IsValidMetacellSize(m)) {
    return Status::InvalidArgument("metacell size " + std::to_string(m) + ": expected 4, 8 or 16");
  }
  if (MetacellGrid(dims, m).total() > std::numeric_limits<uint32_t>::max()) {
    return Status::InvalidArgument("volume " + DimsToString(dims) + ": more than 2^32 metacells of size " +
                                   std::to_string(m) + "; use a larger metacell size");
  }
  return Status::Ok();
}

}  // namespace voxstore
