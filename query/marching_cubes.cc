#include "query/marching_cubes.h"

#include <algorithm>
#include <cassert>
#include <vector>

namespace voxstore::query {
namespace {

struct CubeFace {
  std::array<int, 4> corners;  // in cyclic order around the face
  std::array<int, 3> outward;  // outward normal
};

constexpr std::array<CubeFace, 6> kCubeFaces = {{
    {{0, 1, 5, 4}, {0, -1, 0}},
    {{1, 2, 6, 5}, {1, 0, 0}},
    {{2, 3, 7, 6}, {0, 1, 0}},
    {{3, 0, 4, 7}, {-1, 0, 0}},
    {{0, 3, 2, 1}, {0, 0, -1}},
    {{4, 5, 6, 7}, {0, 0, 1}},
}};

using Vec = std::array<int, 3>;  // doubled coordinates, so edge midpoints are integral

Vec Sub(const Vec& a, const Vec& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec Cross(const Vec& a, const Vec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
int Dot(const Vec& a, const Vec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

Vec CornerPoint(int c) { return {2 * kCubeCorners[c][0], 2 * kCubeCorners[c][1], 2 * kCubeCorners[c][2]}; }
Vec EdgeMidpoint(int e) {
  const Vec a = CornerPoint(kCubeEdges[e][0]), b = CornerPoint(kCubeEdges[e][1]);
  return {(a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2};
}

int EdgeBetween(int a, int b) {
  for (int e = 0; e < 12; ++e) {
    if ((kCubeEdges[e][0] == a && kCubeEdges[e][1] == b) || (kCubeEdges[e][0] == b && kCubeEdges[e][1] == a)) {
      return e;
    }
  }
  assert(false && "corners are not adjacent");
  return -1;
}

// One crossing segment on a face: from edge `from` to edge `to`, cutting off `inside_corner`'s side.
struct Segment {
  int from, to, inside_corner;
};

// The segments of `face` for corner inside-flags `inside`: ambiguous faces keep inside corners apart.
std::vector<Segment> FaceSegments(const CubeFace& face, const std::array<bool, 8>& inside) {
  std::vector<Segment> segments;
  std::vector<int> crossed;
  for (int i = 0; i < 4; ++i) {
    const int a = face.corners[i], b = face.corners[(i + 1) % 4];
    if (inside[a] != inside[b]) crossed.push_back(EdgeBetween(a, b));
  }
  if (crossed.size() == 4) {  // ambiguous: one segment around each inside corner
    for (int i = 0; i < 4; ++i) {
      const int c = face.corners[i];
      if (!inside[c]) continue;
      segments.push_back({EdgeBetween(c, face.corners[(i + 3) % 4]), EdgeBetween(c, face.corners[(i + 1) % 4]), c});
    }
  } else if (crossed.size() == 2) {
    const int c = inside[kCubeEdges[crossed[0]][0]] ? kCubeEdges[crossed[0]][0] : kCubeEdges[crossed[0]][1];
    segments.push_back({crossed[0], crossed[1], c});
  }
  // Orient each segment so that (to − from) × outward points to the inside corner: then the loops
  // wind counter-clockwise seen from the outside (lower-valued) side.
  for (Segment& s : segments) {
    const Vec from = EdgeMidpoint(s.from), to = EdgeMidpoint(s.to);
    const Vec mid = {(from[0] + to[0]), (from[1] + to[1]), (from[2] + to[2])};  // twice the midpoint
    const Vec corner = CornerPoint(s.inside_corner);
    const Vec towards = {2 * corner[0] - mid[0], 2 * corner[1] - mid[1], 2 * corner[2] - mid[2]};
    if (Dot(Cross(Sub(to, from), face.outward), towards) < 0) std::swap(s.from, s.to);
  }
  return segments;
}

CubeCase BuildCase(int index) {
  std::array<bool, 8> inside;
  for (int i = 0; i < 8; ++i) inside[i] = (index >> i) & 1;
  std::array<int, 12> next;
  next.fill(-1);
  for (const CubeFace& face : kCubeFaces) {
    for (const Segment& s : FaceSegments(face, inside)) {
      assert(next[s.from] < 0);
      next[s.from] = s.to;
    }
  }
  CubeCase result;
  std::array<bool, 12> seen{};
  for (int start = 0; start < 12; ++start) {  // loops in order of their lowest edge
    if (next[start] < 0 || seen[start]) continue;
    std::vector<int> loop;
    for (int e = start; !seen[e]; e = next[e]) {
      seen[e] = true;
      loop.push_back(e);
    }
    assert(loop.front() == *std::min_element(loop.begin(), loop.end()));
    for (size_t i = 1; i + 1 < loop.size(); ++i) {
      assert(result.count < kMaxCaseTriangles);
      result.triangles[result.count++] = {static_cast<uint8_t>(loop[0]), static_cast<uint8_t>(loop[i]),
                                          static_cast<uint8_t>(loop[i + 1])};
    }
  }
  return result;
}

MarchingCubesTable BuildTable() {
  MarchingCubesTable table;
  for (int i = 0; i < 256; ++i) table[i] = BuildCase(i);
  return table;
}

}  // namespace

const MarchingCubesTable& GetMarchingCubesTable() {
  static const MarchingCubesTable table = BuildTable();
  return table;
}

}  // namespace voxstore::query
