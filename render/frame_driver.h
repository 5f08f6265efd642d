// RunFrame: the frame loop both ray casters (iso_renderer.cc, dvr_renderer.cc) run around their
// own per-pixel cast (dissertation §5.4, §6.1.4).
//
// k = 0 baseline: every pixel, static 8 × 8 tiles in raster order handed out dynamically over a
// ThreadTeam. Hybrid (k >= 1): Phase I fills the bounded block lists (the caller's
// generate_lists), the tiles are Z-ordered, weighed by the caller's rule and grouped
// (tile_schedule.h), and the listed blocks are prefetched into the given caches; Phase II hands
// the groups out dynamically and casts every pixel of a weighted tile whose group's list is
// non-empty (or, with cast_groups, every 2 × 2 group of such a tile whose list is non-empty).
// The cast is `Status cast(int t, int i, int j, const BlockLists* lists, ThreadWork* work)` with t
// the thread's index in [0, threads) (lists is null in the baseline); it is called concurrently,
// each thread with its own `work`, a local of the thread (so per-ray counter updates share no
// cache line with another thread) copied into stats->per_thread[t] when the thread ends. Callers
// keep their own per-thread state the same way (indexed by t, padded to a cache line). RunFrame
// fills the FrameStats fields (frame_stats.h) and the FrameThreadWork times and Phase I counters;
// it sums rays and traversal_steps over the threads. The caller sums its own counters.
// The spec is not owned; the caches must outlive the prefetch (BlockCache::Prefetch).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <vector>

#include "render/block_cache.h"
#include "render/block_lists.h"
#include "render/frame_stats.h"
#include "render/thread_team.h"
#include "render/tile_schedule.h"
#include "voxstore/progress.h"
#include "voxstore/status.h"

namespace voxstore::render {

struct FrameSpec {
  int width = 0;
  int height = 0;
  int threads = 1;
  int k = 0;  // list bound per 2 × 2 group; 0 = baseline (the fields below are then unused)
  TileWeightRule weight_rule = TileWeightRule::kNonEmptyLists;
  // Phase I: fills the lists, returns one entry per thread.
  std::function<std::vector<Phase1ThreadWork>(BlockLists*)> generate_lists;
  int64_t total_blocks = 0;          // the volume's block count
  std::vector<BlockCache*> prefetch;  // caches to page the listed blocks into, in this order; empty: none
  // Hybrid Phase II calls the cast once per 2 × 2 group (BlockLists::kGroupSize), with the group's
  // first pixel, instead of once per pixel: the caster then traces the group's rays together.
  bool cast_groups = false;
  // Told the frame's tiles (Start once, Advance per tile done) and asked before each tile whether to
  // stop: the frame then ends with kCancelled. May be null.
  Progress* progress = nullptr;
};

// The hybrid frame's Phase I output: the lists and the Phase II schedule.
struct HybridSchedule {
  BlockLists lists;
  std::vector<Phase1ThreadWork> phase1;
  std::vector<Tile> tiles;       // Z-ordered
  std::vector<int64_t> weights;  // per tile
  std::vector<TileGroup> groups;
};

// Runs Phase I and the prefetch of a hybrid frame. REQUIRES: spec.k >= 1.
HybridSchedule PlanHybridFrame(const FrameSpec& spec);

double SecondsSince(std::chrono::steady_clock::time_point start);

namespace frame_internal {

// Before a tile: kCancelled when the frame's Progress asks to stop.
inline Status CheckNotCancelled(const FrameSpec& spec) {
  return spec.progress != nullptr && spec.progress->Cancelled() ? Status::Cancelled("render cancelled") : Status::Ok();
}

inline void TileDone(const FrameSpec& spec) {
  if (spec.progress != nullptr) spec.progress->Advance(1);
}

template <typename ThreadWork, typename CastPixel>
Status RunBaseline(const FrameSpec& spec, FrameStats<ThreadWork>* stats, CastPixel& cast) {
  const auto start = std::chrono::steady_clock::now();
  const int w = spec.width, h = spec.height;
  const int tx = (w + kTileSize - 1) / kTileSize, ty = (h + kTileSize - 1) / kTileSize;
  std::atomic<int> next{0};
  stats->tile_groups = int64_t{tx} * ty;
  if (spec.progress != nullptr) spec.progress->Start(static_cast<uint64_t>(tx) * ty);
  ThreadTeam team;
  Status s = team.Run(spec.threads, [&](int t) -> Status {
    const auto thread_start = std::chrono::steady_clock::now();
    ThreadWork work{};
    for (int tile; !team.failed() && (tile = next.fetch_add(1)) < tx * ty;) {
      VOXSTORE_RETURN_IF_ERROR(CheckNotCancelled(spec));
      const int x0 = tile % tx * kTileSize, y0 = tile / tx * kTileSize;
      for (int j = y0; j < std::min(y0 + kTileSize, h); ++j)
        for (int i = x0; i < std::min(x0 + kTileSize, w); ++i) {
          VOXSTORE_RETURN_IF_ERROR(cast(t, i, j, static_cast<const BlockLists*>(nullptr), &work));
        }
      TileDone(spec);
    }
    work.phase2_seconds = SecondsSince(thread_start);
    stats->per_thread[t] = work;
    return Status::Ok();
  });
  stats->phase2_seconds = SecondsSince(start);
  return s;
}

template <typename ThreadWork, typename CastPixel>
Status RunHybrid(const FrameSpec& spec, FrameStats<ThreadWork>* stats, CastPixel& cast) {
  auto start = std::chrono::steady_clock::now();
  const HybridSchedule plan = PlanHybridFrame(spec);
  for (int t = 0; t < spec.threads; ++t) {
    stats->per_thread[t].phase1_seconds = plan.phase1[t].seconds;
    stats->per_thread[t].phase1_nodes = plan.phase1[t].nodes_visited;
    stats->lists_full += plan.phase1[t].lists_full;
  }
  stats->tile_groups = static_cast<int64_t>(plan.groups.size());
  stats->phase1_seconds = SecondsSince(start);
  if (spec.progress != nullptr) spec.progress->Start(plan.tiles.size());

  start = std::chrono::steady_clock::now();
  std::atomic<size_t> next{0};
  ThreadTeam team;
  Status s = team.Run(spec.threads, [&](int t) -> Status {
    const auto thread_start = std::chrono::steady_clock::now();
    ThreadWork work = stats->per_thread[t];  // Phase I fields
    for (size_t g; !team.failed() && (g = next.fetch_add(1)) < plan.groups.size();) {
      for (int n = plan.groups[g].first; n < plan.groups[g].last; ++n) {
        VOXSTORE_RETURN_IF_ERROR(CheckNotCancelled(spec));
        TileDone(spec);
        if (plan.weights[n] == 0) continue;
        const Tile& tile = plan.tiles[n];
        const int stride = spec.cast_groups ? kGroupSize : 1;  // tiles hold whole groups
        for (int j = tile.y0; j < std::min(tile.y0 + kTileSize, spec.height); j += stride)
          for (int i = tile.x0; i < std::min(tile.x0 + kTileSize, spec.width); i += stride) {
            if (plan.lists.List(plan.lists.Group(i, j)).empty()) continue;
            VOXSTORE_RETURN_IF_ERROR(cast(t, i, j, &plan.lists, &work));
          }
      }
    }
    work.phase2_seconds = SecondsSince(thread_start);
    stats->per_thread[t] = work;
    return Status::Ok();
  });
  stats->phase2_seconds = SecondsSince(start);
  // What the frame listed and did not need is not read, and the batch in flight lands in this
  // frame's statistics rather than the next one's.
  for (BlockCache* cache : spec.prefetch) cache->EndPrefetch();
  return s;
}

}  // namespace frame_internal

template <typename ThreadWork, typename CastPixel>
Status RunFrame(const FrameSpec& spec, FrameStats<ThreadWork>* stats, CastPixel&& cast) {
  const auto start = std::chrono::steady_clock::now();
  stats->per_thread.assign(static_cast<size_t>(spec.threads), ThreadWork{});
  VOXSTORE_RETURN_IF_ERROR(spec.k == 0 ? frame_internal::RunBaseline(spec, stats, cast)
                                       : frame_internal::RunHybrid(spec, stats, cast));
  stats->total_seconds = SecondsSince(start);
  for (const ThreadWork& w : stats->per_thread) {
    stats->rays += w.rays;
    stats->traversal_steps += w.traversal_steps;
  }
  return Status::Ok();
}

}  // namespace voxstore::render
