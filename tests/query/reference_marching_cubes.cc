#include "tests/query/reference_marching_cubes.h"

#include <map>
#include <tuple>

#include "query/marching_cubes.h"

namespace voxstore::query::testing {

template <typename T>
Mesh ReferenceMarchingCubes(const Volume<T>& volume, double iso) {
  const MarchingCubesTable& table = GetMarchingCubesTable();
  std::map<std::tuple<int64_t, int64_t, int64_t, int>, uint32_t> vertex_of_edge;
  Mesh mesh;
  auto vertex = [&](int64_t x, int64_t y, int64_t z, int axis) -> uint32_t {
    auto [it, inserted] = vertex_of_edge.try_emplace({x, y, z, axis}, static_cast<uint32_t>(mesh.vertex_count()));
    if (!inserted) return it->second;
    const double v0 = volume.at(x, y, z);
    const double v1 = volume.at(x + (axis == 0), y + (axis == 1), z + (axis == 2));
    const double t = (iso - v0) / (v1 - v0);
    mesh.positions.push_back(static_cast<float>(x + (axis == 0 ? t : 0.0)));
    mesh.positions.push_back(static_cast<float>(y + (axis == 1 ? t : 0.0)));
    mesh.positions.push_back(static_cast<float>(z + (axis == 2 ? t : 0.0)));
    return it->second;
  };
  for (int64_t z = 0; z + 1 < volume.dims.z; ++z) {
    for (int64_t y = 0; y + 1 < volume.dims.y; ++y) {
      for (int64_t x = 0; x + 1 < volume.dims.x; ++x) {
        int cube_case = 0;
        for (int c = 0; c < 8; ++c) {
          const auto& d = kCubeCorners[c];
          if (static_cast<double>(volume.at(x + d[0], y + d[1], z + d[2])) >= iso) cube_case |= 1 << c;
        }
        const CubeCase& cube = table[cube_case];
        for (int t = 0; t < cube.count; ++t) {
          for (int e : cube.triangles[t]) {
            const auto& lower = kCubeCorners[kCubeEdges[e][0]];
            mesh.triangles.push_back(vertex(x + lower[0], y + lower[1], z + lower[2], kCubeEdgeAxis[e]));
          }
        }
      }
    }
  }
  return mesh;
}

template Mesh ReferenceMarchingCubes<uint8_t>(const Volume<uint8_t>&, double);
template Mesh ReferenceMarchingCubes<uint16_t>(const Volume<uint16_t>&, double);
template Mesh ReferenceMarchingCubes<int16_t>(const Volume<int16_t>&, double);
template Mesh ReferenceMarchingCubes<float>(const Volume<float>&, double);

}  // namespace voxstore::query::testing
