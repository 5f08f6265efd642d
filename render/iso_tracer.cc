#include "render/iso_tracer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "render/ray_cell_intersection.h"

namespace voxstore::render {
namespace {

// Enlargement of node boxes (voxels): keeps node culling conservative against rounding.
constexpr double kNodeSlack = 1e-6;
constexpr double kInf = std::numeric_limits<double>::infinity();

Vec3 ToVec(const std::array<int64_t, 3>& a) {
  return {static_cast<double>(a[0]), static_cast<double>(a[1]), static_cast<double>(a[2])};
}

// RayBox for a Ray::regular ray: the near plane of each axis is picked by the sign of dir rather
// than by swapping the two distances, which gives RayBox's values bit for bit (for a finite
// nonzero 1/dir, (lo − o)/d and (hi − o)/d are ordered as the sign says).
[[gnu::always_inline]] inline bool RegularRayBox(const Ray& ray, const Vec3& lo, const Vec3& hi, double* t0,
                                                 double* t1) {
  double near = -kInf, far = kInf;
  for (int a = 0; a < 3; ++a) {
    const bool negative = (ray.sign_mask >> a) & 1;
    near = std::max(near, ((negative ? hi[a] : lo[a]) - ray.origin[a]) * ray.inv_dir[a]);
    far = std::min(far, ((negative ? lo[a] : hi[a]) - ray.origin[a]) * ray.inv_dir[a]);
  }
  *t0 = near;
  *t1 = far;
  return near <= far;
}

// Whether the ray (t >= 0) meets the node box [lo, hi] enlarged by kNodeSlack.
[[gnu::always_inline]] inline bool RayMeetsNode(const Ray& ray, const Vec3& lo, const Vec3& hi) {
  const Vec3 slack{kNodeSlack, kNodeSlack, kNodeSlack};
  double t0, t1;
  const bool meets = ray.regular ? RegularRayBox(ray, lo - slack, hi + slack, &t0, &t1)
                                 : RayBox(ray, lo - slack, hi + slack, &t0, &t1);
  return meets && t1 >= 0;
}

// Whether the ray (t >= 0) meets a block's node box: its real cells from `origin`.
[[gnu::always_inline]] inline bool RayMeetsBlock(const Ray& ray, const std::array<int64_t, 3>& origin,
                                                 const std::array<int, 3>& cells) {
  const Vec3 lo = ToVec(origin);
  return RayMeetsNode(ray, lo, lo + Vec3{double(cells[0]), double(cells[1]), double(cells[2])});
}

// One ray's front-to-back walk through one block's min/max octree, kB (4 or 8) cells per side:
// the levels and strides are constants, a child's range is tested before it is entered, and the
// root's box is not tested again (TraceBlock has). Visits and counts the same nodes,
// and intersects the same cells in the same order, as a walk testing every node's box would.
template <int kB>
class OctreeWalk {
 public:
  OctreeWalk(const Ray& ray, const CachedBlock& block, double iso, RayWork* work, std::optional<IsoHit>* hit)
      : ray_(ray), block_(block), iso_(iso), work_(work), hit_(hit) {}

  bool Run() {
    ++work_->traversal_steps;
    return block_.octree.node(0, 0, 0, 0).Active(iso_) && Node<0>(0, 0, 0);
  }

 private:
  static constexpr int kSide = kB + 1;
  static constexpr int kLeafLevel = kB == 4 ? 1 : 2;

  // Node (x, y, z) of `kLevel`, counted and active.
  template <int kLevel>
  bool Node(int x, int y, int z) {
    constexpr int s = kB >> kLevel;
    if constexpr (kLevel > 0) {
      const auto& o = block_.origin;
      const auto& cells = block_.cells;
      const Vec3 lo{double(o[0] + x * s), double(o[1] + y * s), double(o[2] + z * s)};
      const Vec3 hi{double(o[0] + std::min(x * s + s, cells[0])), double(o[1] + std::min(y * s + s, cells[1])),
                    double(o[2] + std::min(z * s + s, cells[2]))};
      if (!RayMeetsNode(ray_, lo, hi)) return false;
    }
    if constexpr (kLevel == kLeafLevel) {
      return LeafCells(x, y, z);
    } else {
      for (int i = 0; i < 8; ++i) {
        const int c = i ^ ray_.sign_mask;
        const int cx = 2 * x + (c & 1), cy = 2 * y + ((c >> 1) & 1), cz = 2 * z + (c >> 2);
        ++work_->traversal_steps;
        if (block_.octree.node(kLevel + 1, cx, cy, cz).Active(iso_) && Node<kLevel + 1>(cx, cy, cz)) return true;
      }
      return false;
    }
  }

  // The 2 × 2 × 2 cells of leaf (x, y, z), front to back: the first crossing of λ.
  bool LeafCells(int x, int y, int z) {
    const auto& origin = block_.origin;
    const auto& cells = block_.cells;
    // Ray distances of the leaf's three planes per axis, shared by its cells (RayBox's values).
    double planes[3][3];
    const int first[3] = {2 * x, 2 * y, 2 * z};
    for (int a = 0; a < 3; ++a) {
      for (int j = 0; j < 3; ++j) planes[a][j] = (double(origin[a] + first[a] + j) - ray_.origin[a]) * ray_.inv_dir[a];
    }
    for (int i = 0; i < 8; ++i) {
      const int c = i ^ ray_.sign_mask;
      const int cx = first[0] + (c & 1), cy = first[1] + ((c >> 1) & 1), cz = first[2] + (c >> 2);
      if (cx >= cells[0] || cy >= cells[1] || cz >= cells[2]) continue;
      // The ray meets at most 4 of the 8 cells: test the box before gathering the corners.
      const Vec3 cell_lo{double(origin[0] + cx), double(origin[1] + cy), double(origin[2] + cz)};
      double t0, t1;
      if (ray_.regular) {
        t0 = -kInf;
        t1 = kInf;
        for (int a = 0; a < 3; ++a) {
          const int bit = (c >> a) & 1, negative = (ray_.sign_mask >> a) & 1;
          t0 = std::max(t0, planes[a][bit + negative]);
          t1 = std::min(t1, planes[a][bit + 1 - negative]);
        }
        if (!(t0 <= t1) || t1 < 0) continue;
      } else if (!RayBox(ray_, cell_lo, cell_lo + Vec3{1, 1, 1}, &t0, &t1) || t1 < 0) {
        continue;
      }
      const float* corner0 = block_.values.data() + cx + kSide * (cy + kSide * cz);
      CellCorners corners;
      double lo = kInf, hi = -kInf;
      for (int k = 0; k < 8; ++k) {
        const double v = corner0[(k & 1) + kSide * (((k >> 1) & 1) + kSide * (k >> 2))];
        corners.v[k] = v;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
      if (!(lo < iso_ && iso_ <= hi)) continue;
      ++work_->intersections;
      const Vec3 p = ray_.origin - cell_lo;
      const std::optional<double> t = IntersectTrilinearCell(corners, p, ray_.dir, std::max(t0, 0.0), t1, iso_);
      if (!t) continue;
      Vec3 q = p + ray_.dir * *t;
      q = {std::clamp(q.x, 0.0, 1.0), std::clamp(q.y, 0.0, 1.0), std::clamp(q.z, 0.0, 1.0)};
      *hit_ = IsoHit{*t, TrilinearGradient(corners, q)};
      return true;
    }
    return false;
  }

  const Ray& ray_;
  const CachedBlock& block_;
  const double iso_;
  RayWork* work_;
  std::optional<IsoHit>* hit_;
};

}  // namespace

Ray::Ray(const Vec3& o, const Vec3& d) : origin(o), dir(d), inv_dir{1 / d.x, 1 / d.y, 1 / d.z} {
  sign_mask = (d.x < 0 ? 1 : 0) | (d.y < 0 ? 2 : 0) | (d.z < 0 ? 4 : 0);
  regular = true;
  for (int a = 0; a < 3; ++a) regular = regular && dir[a] != 0 && std::isfinite(inv_dir[a]);
}

Status IsoTracer::TraceBlock(const Ray& ray, uint32_t id, IsoBlockMemo* memo, RayWork* work,
                             std::optional<IsoHit>* hit) const {
  ++work->traversal_steps;
  // A block in the memo gives its box without the grid's divisions.
  const IsoBlockMemo::Slot* slot = memo->Find(id);
  if (slot) {
    if (!RayMeetsBlock(ray, slot->block->origin, slot->block->cells)) return Status::Ok();
  } else {
    const BlockGrid& grid = volume_->grid();
    if (!RayMeetsBlock(ray, grid.Origin(id), grid.CellExtent(id))) return Status::Ok();
    VOXSTORE_ASSIGN_OR_RETURN(slot, memo->Get(volume_->cache(), id,
                                              [](const CachedBlock&, IsoBlockExtra*) { return Status::Ok(); }));
  }
  const CachedBlock& block = *slot->block;
  if (block.octree.b() == 4) {
    OctreeWalk<4>(ray, block, iso_, work, hit).Run();
  } else {
    OctreeWalk<8>(ray, block, iso_, work, hit).Run();
  }
  return Status::Ok();
}

Status IsoTracer::TraceVolume(const Ray& ray, std::span<const uint32_t> skip, IsoBlockMemo* memo, RayWork* work,
                              std::optional<IsoHit>* hit) const {
  const index::BonoTree& bono = volume_->bono();
  const BlockGrid& grid = volume_->grid();
  const Dims& d = grid.dims();
  // Depth first and front to back without recursion: a node's children are pushed back to front.
  // At most 7 siblings wait per inner level, and the root's level is at most 32 (32-bit block ids).
  struct Pending {
    uint32_t node;
    std::array<int64_t, 3> origin;  // in blocks
  };
  Pending stack[7 * 32 + 1];
  int size = 0;
  stack[size++] = {0, {0, 0, 0}};
  while (size > 0 && !*hit) {
    const Pending pending = stack[--size];
    const index::BonoTree::Node& node = bono.nodes()[pending.node];
    if (!node.range.Active(iso_)) continue;
    if (node.leaf()) {
      if (std::find(skip.begin(), skip.end(), node.first) != skip.end()) continue;
      VOXSTORE_RETURN_IF_ERROR(TraceBlock(ray, node.first, memo, work, hit));
      continue;
    }
    ++work->traversal_steps;
    const std::array<int64_t, 3>& origin = pending.origin;
    const int64_t span = int64_t{grid.b()} << node.level;
    const Vec3 lo = ToVec(origin) * grid.b();
    const Vec3 hi{double(std::min(origin[0] * grid.b() + span, d.x - 1)),
                  double(std::min(origin[1] * grid.b() + span, d.y - 1)),
                  double(std::min(origin[2] * grid.b() + span, d.z - 1))};
    if (!RayMeetsNode(ray, lo, hi)) continue;
    for (int i = 7; i >= 0; --i) {
      const int c = i ^ ray.sign_mask;
      if ((node.child_mask >> c) & 1) {
        stack[size++] = {bono.Child(node, c), index::BonoTree::ChildOrigin(origin, node.level, c)};
      }
    }
  }
  return Status::Ok();
}

std::array<float, 4> ShadeHit(const Ray& ray, const IsoHit& hit) {
  constexpr double kAmbient = 0.15;
  constexpr std::array<double, 3> kSurface = {1.0, 0.88, 0.72};
  const double g = Length(hit.gradient);
  const double diffuse = g > 0 ? std::abs(Dot(hit.gradient, ray.dir)) / g : 1.0;
  const double intensity = kAmbient + (1 - kAmbient) * diffuse;
  return {static_cast<float>(kSurface[0] * intensity), static_cast<float>(kSurface[1] * intensity),
          static_cast<float>(kSurface[2] * intensity), 1.0f};
}

}  // namespace voxstore::render
