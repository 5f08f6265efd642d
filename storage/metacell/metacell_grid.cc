#include "storage/metacell/metacell_grid.h"

namespace voxstore {

Status MetacellGrid::Validate(Dims dims, int m) {
  return ValidateCubes(dims, m, IsValidMetacellSize(m), "metacell", "4, 8 or 16");
}

}  // namespace voxstore
