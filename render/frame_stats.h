// FrameThreadWork / FrameStats: the statistics both ray casters (iso_renderer.h, dvr_renderer.h)
// report for a frame. Each renderer's own structs derive from these and add their counters
// (intersections, composition steps, ...). The frame driver (frame_driver.h) fills these fields.
// Plain values, returned with the image; not synchronised.
#pragma once

#include <cstdint>
#include <vector>

namespace voxstore::render {

struct FrameThreadWork {
  int64_t rays = 0;             // rays this thread cast
  int64_t traversal_steps = 0;  // nodes it visited in Phase II
  int64_t phase1_nodes = 0;     // BONO nodes it projected in Phase I
  double phase1_seconds = 0;
  double phase2_seconds = 0;
};

template <typename ThreadWork>
struct FrameStats {
  double phase1_seconds = 0;
  double phase2_seconds = 0;
  double total_seconds = 0;
  int64_t rays = 0;              // rays cast (hybrid: pixels with a non-empty list)
  int64_t rays_without_hit = 0;  // cast rays that found nothing (iso: no surface; DVR: nothing with α > 0)
  int64_t resumed_rays = 0;      // rays continued through the BONO tree after a full list
  int64_t traversal_steps = 0;   // BONO and octree nodes visited in Phase II (DVR: to leap empty space)
  int64_t lists_full = 0;        // lists that reached k
  int64_t tile_groups = 0;       // Phase II jobs
  std::vector<ThreadWork> per_thread;
};

}  // namespace voxstore::render
