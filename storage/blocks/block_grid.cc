#include "storage/blocks/block_grid.h"

namespace voxstore {

Status BlockGrid::Validate(Dims dims, int b) { return ValidateCubes(dims, b, IsValidBlockSize(b), "block", "4 or 8"); }

}  // namespace voxstore
