// IsoTracer: the per-ray work shared by the hybrid caster and the octree baseline — the first
// isosurface crossing of a ray inside one block (front-to-back walk of the block's min/max
// octree, exact intersection of every active cell met) or over the whole volume (front-to-back
// BONO traversal), and diffuse shading of a hit.
//
// Node boxes are tested slightly enlarged and cell boxes exactly, so the first hit of a ray is the
// same whatever path reached its cell (block size, list order, k, thread): every caster produces
// the same image. Committed once per frame (volume, λ); thread-safe: Trace* may run concurrently,
// each thread with its own IsoBlockMemo.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <utility>

#include "render/block_memo.h"
#include "render/paged_volume.h"
#include "voxstore/vec3.h"

namespace voxstore::render {

struct Ray {
  Ray(const Vec3& o, const Vec3& d);
  Vec3 origin, dir, inv_dir;
  int sign_mask = 0;  // bit a set when dir[a] < 0: the octant a front-to-back walk enters first
  // Every dir[a] != 0 with a finite inv_dir[a]: a box's near and far planes per axis follow from
  // sign_mask alone (the isosurface walk's shortcut; RayBox serves every ray).
  bool regular = false;
};

// Ray interval [*t0, *t1] inside the box [lo, hi] (t unrestricted); false when the ray misses it.
// Inline: the casters call it for every node and cell they visit.
inline bool RayBox(const Ray& ray, const Vec3& lo, const Vec3& hi, double* t0, double* t1) {
  double near = -std::numeric_limits<double>::infinity(), far = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (ray.dir[a] == 0) {
      if (ray.origin[a] < lo[a] || ray.origin[a] > hi[a]) return false;
      continue;
    }
    double ta = (lo[a] - ray.origin[a]) * ray.inv_dir[a];
    double tb = (hi[a] - ray.origin[a]) * ray.inv_dir[a];
    if (ta > tb) std::swap(ta, tb);
    near = std::max(near, ta);
    far = std::min(far, tb);
  }
  *t0 = near;
  *t1 = far;
  return near <= far;
}

struct RayWork {
  int64_t traversal_steps = 0;  // BONO and octree nodes visited
  int64_t intersections = 0;    // exact ray–cell intersections computed
};

struct IsoHit {
  double t = 0;   // distance from the ray origin (the eye)
  Vec3 gradient;  // of the trilinear interpolant at the hit
};

// The isosurface caster memoises blocks only (block_memo.h); one memo per thread.
struct IsoBlockExtra {};
using IsoBlockMemo = BlockMemo<IsoBlockExtra>;

class IsoTracer {
 public:
  IsoTracer(PagedVolume* volume, double iso) : volume_(volume), iso_(iso) {}

  // First crossing inside block `id`, or nullopt in *hit. Tests the block's box first (one
  // traversal step) and reads the block only when the ray (t >= 0) meets it.
  Status TraceBlock(const Ray& ray, uint32_t id, IsoBlockMemo* memo, RayWork* work, std::optional<IsoHit>* hit) const;
  // First crossing over the whole volume, skipping the blocks listed in `skip`.
  Status TraceVolume(const Ray& ray, std::span<const uint32_t> skip, IsoBlockMemo* memo, RayWork* work,
                     std::optional<IsoHit>* hit) const;

 private:
  PagedVolume* volume_;
  double iso_;
};

// RGBA of a hit under the diffuse model with a headlight (two-sided: |n·d|), alpha 1.
std::array<float, 4> ShadeHit(const Ray& ray, const IsoHit& hit);

}  // namespace voxstore::render
