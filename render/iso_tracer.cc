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

bool RayMeetsNode(const Ray& ray, Vec3 lo, Vec3 hi) {
  const Vec3 slack{kNodeSlack, kNodeSlack, kNodeSlack};
  double t0, t1;
  return RayBox(ray, lo - slack, hi + slack, &t0, &t1) && t1 >= 0;
}

Vec3 ToVec(const std::array<int64_t, 3>& a) {
  return {static_cast<double>(a[0]), static_cast<double>(a[1]), static_cast<double>(a[2])};
}

}  // namespace

Ray::Ray(const Vec3& o, const Vec3& d) : origin(o), dir(d), inv_dir{1 / d.x, 1 / d.y, 1 / d.z} {
  sign_mask = (d.x < 0 ? 1 : 0) | (d.y < 0 ? 2 : 0) | (d.z < 0 ? 4 : 0);
}

bool IsoTracer::MeetsBlock(const Ray& ray, uint32_t id, RayWork* work) const {
  ++work->traversal_steps;
  const BlockGrid& grid = volume_->grid();
  const Vec3 lo = ToVec(grid.Origin(id));
  const auto cells = grid.CellExtent(id);
  return RayMeetsNode(ray, lo, lo + Vec3{double(cells[0]), double(cells[1]), double(cells[2])});
}

bool IsoTracer::TraceLeafCells(const Ray& ray, const CachedBlock& block, int x, int y, int z, RayWork* work,
                               std::optional<IsoHit>* hit) const {
  const auto& origin = block.origin;
  const auto& cells = block.cells;
  const int side = volume_->grid().side();
  for (int i = 0; i < 8; ++i) {
    const int c = i ^ ray.sign_mask;
    const int cx = 2 * x + (c & 1), cy = 2 * y + ((c >> 1) & 1), cz = 2 * z + (c >> 2);
    if (cx >= cells[0] || cy >= cells[1] || cz >= cells[2]) continue;
    // The ray meets at most 4 of the 8 cells: test the box before gathering the corners.
    const Vec3 cell_lo{double(origin[0] + cx), double(origin[1] + cy), double(origin[2] + cz)};
    double t0, t1;
    if (!RayBox(ray, cell_lo, cell_lo + Vec3{1, 1, 1}, &t0, &t1) || t1 < 0) continue;
    CellCorners corners;
    double lo = kInf, hi = -kInf;
    for (int k = 0; k < 8; ++k) {
      const double v = block.values[(cx + (k & 1)) + side * ((cy + ((k >> 1) & 1)) + side * (cz + (k >> 2)))];
      corners.v[k] = v;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    if (!(lo < iso_ && iso_ <= hi)) continue;
    ++work->intersections;
    const Vec3 p = ray.origin - cell_lo;
    const std::optional<double> t = IntersectTrilinearCell(corners, p, ray.dir, std::max(t0, 0.0), t1, iso_);
    if (!t) continue;
    Vec3 q = p + ray.dir * *t;
    q = {std::clamp(q.x, 0.0, 1.0), std::clamp(q.y, 0.0, 1.0), std::clamp(q.z, 0.0, 1.0)};
    *hit = IsoHit{*t, TrilinearGradient(corners, q)};
    return true;
  }
  return false;
}

bool IsoTracer::TraceOctree(const Ray& ray, const CachedBlock& block, int level, int x, int y, int z,
                            RayWork* work, std::optional<IsoHit>* hit) const {
  ++work->traversal_steps;
  if (!block.octree.node(level, x, y, z).Active(iso_)) return false;
  const int s = block.octree.b() >> level;
  const auto& origin = block.origin;
  const auto& cells = block.cells;
  const Vec3 lo{double(origin[0] + x * s), double(origin[1] + y * s), double(origin[2] + z * s)};
  const Vec3 hi{double(origin[0] + std::min(x * s + s, cells[0])), double(origin[1] + std::min(y * s + s, cells[1])),
                double(origin[2] + std::min(z * s + s, cells[2]))};
  if (!RayMeetsNode(ray, lo, hi)) return false;
  if (level == block.octree.leaf_level()) return TraceLeafCells(ray, block, x, y, z, work, hit);
  for (int i = 0; i < 8; ++i) {
    const int c = i ^ ray.sign_mask;
    if (TraceOctree(ray, block, level + 1, 2 * x + (c & 1), 2 * y + ((c >> 1) & 1), 2 * z + (c >> 2), work, hit)) {
      return true;
    }
  }
  return false;
}

Status IsoTracer::TraceBlock(const Ray& ray, uint32_t id, IsoBlockMemo* memo, RayWork* work,
                             std::optional<IsoHit>* hit) const {
  VOXSTORE_ASSIGN_OR_RETURN(const IsoBlockMemo::Slot* slot,
                            memo->Get(volume_->cache(), id, [](const CachedBlock&, IsoBlockExtra*) { return Status::Ok(); }));
  TraceOctree(ray, *slot->block, 0, 0, 0, 0, work, hit);
  return Status::Ok();
}

Status IsoTracer::TraceBonoNode(const Ray& ray, uint32_t index, const std::array<int64_t, 3>& origin,
                                std::span<const uint32_t> skip, IsoBlockMemo* memo, RayWork* work,
                                std::optional<IsoHit>* hit) const {
  const index::BonoTree& bono = volume_->bono();
  const index::BonoTree::Node& node = bono.nodes()[index];
  if (!node.range.Active(iso_)) return Status::Ok();
  if (node.leaf()) {
    if (std::find(skip.begin(), skip.end(), node.first) != skip.end()) return Status::Ok();
    if (!MeetsBlock(ray, node.first, work)) return Status::Ok();
    return TraceBlock(ray, node.first, memo, work, hit);
  }
  ++work->traversal_steps;
  const BlockGrid& grid = volume_->grid();
  const Dims& d = grid.dims();
  const int64_t span = int64_t{grid.b()} << node.level;
  const Vec3 lo = ToVec(origin) * grid.b();
  const Vec3 hi{double(std::min(origin[0] * grid.b() + span, d.x - 1)),
                double(std::min(origin[1] * grid.b() + span, d.y - 1)),
                double(std::min(origin[2] * grid.b() + span, d.z - 1))};
  if (!RayMeetsNode(ray, lo, hi)) return Status::Ok();
  for (int i = 0; i < 8 && !*hit; ++i) {
    const int c = i ^ ray.sign_mask;
    if (!((node.child_mask >> c) & 1)) continue;
    VOXSTORE_RETURN_IF_ERROR(TraceBonoNode(ray, bono.Child(node, c), index::BonoTree::ChildOrigin(origin, node.level, c),
                                           skip, memo, work, hit));
  }
  return Status::Ok();
}

Status IsoTracer::TraceVolume(const Ray& ray, std::span<const uint32_t> skip, IsoBlockMemo* memo, RayWork* work,
                              std::optional<IsoHit>* hit) const {
  return TraceBonoNode(ray, 0, {0, 0, 0}, skip, memo, work, hit);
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
