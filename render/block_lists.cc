#include "render/block_lists.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <thread>
#include <utility>

namespace voxstore::render {
namespace {

// Pixel slack of projections (keeps them conservative against rounding).
constexpr double kPixelSlack = 1e-3;

struct GroupRect {
  int x0, y0, x1, y1;  // inclusive; empty when x0 > x1 or y0 > y1
  bool empty() const { return x0 > x1 || y0 > y1; }
};

class Phase1Walker {
 public:
  Phase1Walker(const PagedVolume& volume, const CameraRays& rays, const BonoNodeFilter& contributes, int band_y0,
               int band_y1, BlockLists* lists)
      : volume_(volume), rays_(rays), contributes_(contributes), band_y0_(band_y0), band_y1_(band_y1),
        lists_(lists) {}

  void Walk(uint32_t index, const std::array<int64_t, 3>& origin, Phase1ThreadWork* work) {
    const index::BonoTree& bono = volume_.bono();
    const index::BonoTree::Node& node = bono.nodes()[index];
    if (!contributes_(index)) return;
    ++work->nodes_visited;
    const BlockGrid& grid = volume_.grid();
    const Dims& d = grid.dims();
    const int64_t b = grid.b(), span = b << node.level;
    const double lo[3] = {double(origin[0] * b), double(origin[1] * b), double(origin[2] * b)};
    const double hi[3] = {double(std::min(origin[0] * b + span, d.x - 1)), double(std::min(origin[1] * b + span, d.y - 1)),
                          double(std::min(origin[2] * b + span, d.z - 1))};
    const GroupRect rect = Project(lo, hi);
    if (rect.empty() || AllFull(rect)) return;
    if (node.leaf()) {
      for (int gy = rect.y0; gy <= rect.y1; ++gy)
        for (int gx = rect.x0; gx <= rect.x1; ++gx) {
          const int g = gx + lists_->groups_x() * gy;
          if (lists_->Full(g)) continue;
          lists_->Add(g, node.first);
          if (lists_->Full(g)) ++work->lists_full;
        }
      return;
    }
    // Nearest octant first: along each axis, the half on the eye's side of the split plane.
    const Vec3& eye = rays_.camera().eye;
    const int64_t half = span / 2;
    int near = 0;
    for (int a = 0; a < 3; ++a) {
      if (eye[a] >= double(origin[a] * b + half)) near |= 1 << a;
    }
    for (int i = 0; i < 8; ++i) {
      const int c = i ^ near;
      if ((node.child_mask >> c) & 1) Walk(bono.Child(node, c), index::BonoTree::ChildOrigin(origin, node.level, c), work);
    }
  }

 private:
  // Groups of this band whose pixels' centres may fall inside the projection of the box.
  GroupRect Project(const double lo[3], const double hi[3]) const {
    const int w = rays_.camera().width, h = rays_.camera().height;
    double x_min = INFINITY, x_max = -INFINITY, y_min = INFINITY, y_max = -INFINITY;
    bool behind = false;
    for (int c = 0; c < 8; ++c) {
      const Vec3 p{(c & 1) ? hi[0] : lo[0], (c & 2) ? hi[1] : lo[1], (c & 4) ? hi[2] : lo[2]};
      double px, py, depth;
      rays_.Project(p, &px, &py, &depth);
      if (!(depth > 1e-9)) {
        behind = true;
        break;
      }
      x_min = std::min(x_min, px);
      x_max = std::max(x_max, px);
      y_min = std::min(y_min, py);
      y_max = std::max(y_max, py);
    }
    int px0 = 0, px1 = w - 1, py0 = 0, py1 = h - 1;
    if (!behind) {  // a box reaching behind the eye may cover any pixel
      px0 = static_cast<int>(std::max(0.0, std::ceil(x_min - 0.5 - kPixelSlack)));
      px1 = static_cast<int>(std::min(w - 1.0, std::floor(x_max - 0.5 + kPixelSlack)));
      py0 = static_cast<int>(std::max(0.0, std::ceil(y_min - 0.5 - kPixelSlack)));
      py1 = static_cast<int>(std::min(h - 1.0, std::floor(y_max - 0.5 + kPixelSlack)));
    }
    if (px0 > px1 || py0 > py1) return {1, 1, 0, 0};
    return {px0 / kGroupSize, std::max(py0 / kGroupSize, band_y0_), px1 / kGroupSize,
            std::min(py1 / kGroupSize, band_y1_ - 1)};
  }

  bool AllFull(const GroupRect& r) const {
    for (int gy = r.y0; gy <= r.y1; ++gy)
      for (int gx = r.x0; gx <= r.x1; ++gx)
        if (!lists_->Full(gx + lists_->groups_x() * gy)) return false;
    return true;
  }

  const PagedVolume& volume_;
  const CameraRays& rays_;
  const BonoNodeFilter& contributes_;
  int band_y0_, band_y1_;  // group rows [band_y0_, band_y1_)
  BlockLists* lists_;
};

}  // namespace

BlockLists::BlockLists(int width, int height, int k)
    : groups_x_((width + kGroupSize - 1) / kGroupSize),
      groups_y_((height + kGroupSize - 1) / kGroupSize),
      k_(k),
      offset_(static_cast<size_t>(groups_x_) * groups_y_, 0),
      count_(static_cast<size_t>(groups_x_) * groups_y_, 0) {}

void BlockLists::Allocate() {
  size_t total = 0;
  for (size_t g = 0; g < count_.size(); ++g) {
    offset_[g] = total;
    total += count_[g];
    count_[g] = 0;
  }
  ids_ = buffer_.Reserve(std::max<size_t>(total, 1));  // non-null: the second pass stores
}

namespace {

struct SpareIds {
  std::mutex mu;
  std::unique_ptr<uint32_t[]> data;
  size_t capacity = 0;
};

SpareIds& Spare() {
  static SpareIds spare;
  return spare;
}

}  // namespace

uint32_t* BlockLists::IdBuffer::Reserve(size_t n) {
  if (data_ && capacity_ >= n) return data_.get();
  SpareIds& spare = Spare();
  {
    std::lock_guard<std::mutex> lock(spare.mu);
    if (spare.capacity >= n) {
      data_ = std::move(spare.data);
      capacity_ = std::exchange(spare.capacity, 0);
      return data_.get();
    }
  }
  data_ = std::make_unique_for_overwrite<uint32_t[]>(n);
  capacity_ = n;
  return data_.get();
}

BlockLists::IdBuffer::~IdBuffer() {
  if (!data_) return;
  SpareIds& spare = Spare();
  std::lock_guard<std::mutex> lock(spare.mu);
  if (capacity_ > spare.capacity) {
    spare.data = std::move(data_);
    spare.capacity = capacity_;
  }
}

std::vector<Phase1ThreadWork> GenerateBlockLists(const PagedVolume& volume, const CameraRays& rays, double iso,
                                                 int threads, BlockLists* lists) {
  const auto& nodes = volume.bono().nodes();
  return GenerateBlockLists(
      volume, rays, [&](uint32_t n) { return nodes[n].range.Active(iso); }, threads, lists);
}

std::vector<Phase1ThreadWork> GenerateBlockLists(const PagedVolume& volume, const CameraRays& rays,
                                                 const BonoNodeFilter& contributes, int threads, BlockLists* lists) {
  std::vector<Phase1ThreadWork> work(static_cast<size_t>(threads));
  // Each thread walks for its band of group rows; the count pass's figures are not kept (the fill
  // pass repeats them).
  auto pass = [&](bool fill) {
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) {
      pool.emplace_back([&, t, fill] {
        const auto start = std::chrono::steady_clock::now();
        const int y0 = static_cast<int>(int64_t{lists->groups_y()} * t / threads);
        const int y1 = static_cast<int>(int64_t{lists->groups_y()} * (t + 1) / threads);
        Phase1ThreadWork counted;
        if (y0 < y1) Phase1Walker(volume, rays, contributes, y0, y1, lists).Walk(0, {0, 0, 0}, fill ? &work[t] : &counted);
        work[t].seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      });
    }
    for (auto& th : pool) th.join();
  };
  pass(false);
  lists->Allocate();
  pass(true);
  return work;
}

int64_t TileWeight(const BlockLists& lists, const Tile& tile, TileWeightRule rule) {
  int64_t weight = 0;
  const int gx0 = tile.x0 / kGroupSize, gy0 = tile.y0 / kGroupSize;
  for (int gy = gy0; gy < std::min(gy0 + kTileSize / kGroupSize, lists.groups_y()); ++gy)
    for (int gx = gx0; gx < std::min(gx0 + kTileSize / kGroupSize, lists.groups_x()); ++gx) {
      const size_t size = lists.List(gx + lists.groups_x() * gy).size();
      weight += rule == TileWeightRule::kListSizes ? static_cast<int64_t>(size) : (size > 0 ? 1 : 0);
    }
  return weight;
}

std::vector<uint32_t> ListedBlocksInOrder(const BlockLists& lists, const std::vector<Tile>& tiles,
                                          int64_t total_blocks) {
  std::vector<bool> seen(static_cast<size_t>(total_blocks), false);
  std::vector<uint32_t> order;
  for (const Tile& tile : tiles) {
    const int gx0 = tile.x0 / kGroupSize, gy0 = tile.y0 / kGroupSize;
    for (int gy = gy0; gy < std::min(gy0 + kTileSize / kGroupSize, lists.groups_y()); ++gy)
      for (int gx = gx0; gx < std::min(gx0 + kTileSize / kGroupSize, lists.groups_x()); ++gx)
        for (uint32_t id : lists.List(gx + lists.groups_x() * gy)) {
          if (!seen[id]) {
            seen[id] = true;
            order.push_back(id);
          }
        }
  }
  return order;
}

}  // namespace voxstore::render
