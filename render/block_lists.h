// Phase I of the hybrid caster (dissertation §5.2.2, §5.3.1, §5.4.1): bounded block lists per
// 2 × 2 pixel group, built by a front-to-back traversal of the BONO tree that projects the box of
// every active node onto the screen.
//
// A list holds at most k block IDs, in front-to-back order (children of a BONO node are visited
// nearest-octant-first relative to the eye, which is a visibility order for every ray from it). A
// node is skipped when every list under its projection is full. Each thread builds the lists of
// an equal band of group rows. Projections are conservative: a block whose box a pixel's ray
// meets is projected onto that pixel's group.
// Which nodes count is the caller's: isosurfaces keep the nodes active for λ, DVR the nodes that
// are not transparent (block_discrimination.h).
// BlockLists is a movable value; GenerateBlockLists runs its own threads.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "render/camera.h"
#include "render/paged_volume.h"
#include "render/tile_schedule.h"

namespace voxstore::render {

inline constexpr int kGroupSize = 2;  // pixels per group side

class BlockLists {
 public:
  BlockLists(int width, int height, int k);
  int groups_x() const { return groups_x_; }
  int groups_y() const { return groups_y_; }
  int k() const { return k_; }
  int Group(int px, int py) const { return px / kGroupSize + groups_x_ * (py / kGroupSize); }
  std::span<const uint32_t> List(int group) const { return {ids_ + offset_[group], count_[group]}; }
  bool Full(int group) const { return count_[group] >= static_cast<uint32_t>(k_); }
  // Phase I fills the lists in two passes that add the same blocks in the same order: the first
  // only counts them (no storage yet), Allocate() then packs the lists at their counts and empties
  // them, and the second stores the ids. Packed lists take the blocks listed, not k per group (at
  // 1024² and k = 200, 210 MB whose first touch and scattered writes cost more than the walk).
  void Add(int group, uint32_t id) {
    if (ids_) ids_[offset_[group] + count_[group]] = id;
    ++count_[group];
  }
  void Allocate();

 private:
  // The ids' memory, taken from a process-wide spare where that is large enough and given back to
  // it when the lists go, so that a frame's lists reuse the last frame's pages rather than fault
  // fresh ones in (at 1024², k = 200: 136 MB on the turbulent volume, 0.25 s of page faults on
  // this VM). The spare keeps the largest such buffer of the process alive between frames.
  class IdBuffer {
   public:
    IdBuffer() = default;
    IdBuffer(IdBuffer&&) noexcept = default;
    IdBuffer& operator=(IdBuffer&&) noexcept = default;
    ~IdBuffer();
    // At least n ids (contents unspecified).
    uint32_t* Reserve(size_t n);

   private:
    std::unique_ptr<uint32_t[]> data_;
    size_t capacity_ = 0;
  };

  int groups_x_, groups_y_, k_;
  IdBuffer buffer_;
  uint32_t* ids_ = nullptr;  // in buffer_; list g: [offset_[g], offset_[g] + count_[g]); null until Allocate()
  std::vector<size_t> offset_;
  std::vector<uint32_t> count_;
};

struct Phase1ThreadWork {
  int64_t nodes_visited = 0;  // BONO nodes projected
  int64_t lists_full = 0;     // lists of this thread's band that reached k
  double seconds = 0;
};

// Whether BONO node `node` (an index into volume.bono().nodes()) may contribute to the image; a
// node that may not is skipped with its subtree. Called concurrently.
using BonoNodeFilter = std::function<bool(uint32_t node)>;

// Builds the lists with `threads` threads (one band each). REQUIRES: k >= 1.
std::vector<Phase1ThreadWork> GenerateBlockLists(const PagedVolume& volume, const CameraRays& rays,
                                                 const BonoNodeFilter& contributes, int threads, BlockLists* lists);
// The isosurface lists: nodes active for `iso`.
std::vector<Phase1ThreadWork> GenerateBlockLists(const PagedVolume& volume, const CameraRays& rays, double iso,
                                                 int threads, BlockLists* lists);

// Phase II weight of a tile (§5.4.2): isosurfaces count its non-empty lists; DVR (§6.1.4) sums
// the sizes of its lists.
enum class TileWeightRule { kNonEmptyLists, kListSizes };
int64_t TileWeight(const BlockLists& lists, const Tile& tile, TileWeightRule rule);

// Every listed block once, in the order Phase II over `tiles` first needs it (for prefetching);
// `total_blocks` is the volume's block count.
std::vector<uint32_t> ListedBlocksInOrder(const BlockLists& lists, const std::vector<Tile>& tiles,
                                          int64_t total_blocks);

}  // namespace voxstore::render
