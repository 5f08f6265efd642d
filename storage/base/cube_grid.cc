#include "storage/base/cube_grid.h"

#include <limits>
#include <string>

namespace voxstore {

Status CubeGrid::ValidateCubes(Dims dims, int s, bool size_ok, std::string_view name, std::string_view sizes) {
  VOXSTORE_RETURN_IF_ERROR(ValidateDims(dims, "volume"));
  const std::string cube(name);
  if (!size_ok) {
    return Status::InvalidArgument(cube + " size " + std::to_string(s) + ": expected " + std::string(sizes));
  }
  if (CubeGrid(dims, s).total() > std::numeric_limits<uint32_t>::max()) {
    return Status::InvalidArgument("volume " + DimsToString(dims) + ": more than 2^32 " + cube + "s of size " +
                                   std::to_string(s) + "; use a larger " + cube + " size");
  }
  return Status::Ok();
}

}  // namespace voxstore
