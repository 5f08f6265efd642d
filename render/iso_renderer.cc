#include "render/iso_renderer.h"

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>

#include "render/block_lists.h"
#include "render/iso_tracer.h"
#include "render/thread_team.h"
#include "render/tile_schedule.h"
#include "storage/base/parallel.h"

namespace voxstore::render {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct RayOutcome {
  bool hit = false;
  bool resumed = false;
};

void StoreHit(const Ray& ray, const IsoHit& hit, int i, int j, Image* image) {
  const size_t p = image->Index(i, j);
  const auto rgba = ShadeHit(ray, hit);
  for (int c = 0; c < 4; ++c) image->rgba[4 * p + c] = rgba[c];
  image->depth[p] = static_cast<float>(hit.t);
}

class Renderer {
 public:
  Renderer(PagedVolume* volume, const Camera& camera, const IsoRenderOptions& options, int threads)
      : volume_(volume), rays_(camera), options_(options), threads_(threads), tracer_(volume, options.iso),
        image_(camera.width, camera.height) {
    stats_.per_thread.resize(static_cast<size_t>(threads));
  }

  Result<IsoRenderResult> Run() {
    const auto start = Clock::now();
    if (options_.k == 0) {
      VOXSTORE_RETURN_IF_ERROR(RunOctree());
    } else {
      VOXSTORE_RETURN_IF_ERROR(RunHybrid());
    }
    stats_.total_seconds = Since(start);
    for (const RenderThreadWork& w : stats_.per_thread) {
      stats_.rays += w.rays;
      stats_.traversal_steps += w.traversal_steps;
      stats_.intersections += w.intersections;
    }
    stats_.rays_without_hit = stats_.rays - hits_.load();
    stats_.resumed_rays = resumed_.load();
    return IsoRenderResult{std::move(image_), std::move(stats_)};
  }

 private:
  // Octree ray caster: every pixel, static 8 x 8 tiles handed out dynamically.
  Status RunOctree() {
    const auto start = Clock::now();
    const int w = image_.width, h = image_.height;
    const int tx = (w + kTileSize - 1) / kTileSize, ty = (h + kTileSize - 1) / kTileSize;
    std::atomic<int> next{0};
    stats_.tile_groups = int64_t{tx} * ty;
    Status s = team_.Run(threads_, [&](int t) -> Status {
      const auto thread_start = Clock::now();
      RenderThreadWork& work = stats_.per_thread[t];
      for (int tile; !team_.failed() && (tile = next.fetch_add(1)) < tx * ty;) {
        const int x0 = tile % tx * kTileSize, y0 = tile / tx * kTileSize;
        for (int j = y0; j < std::min(y0 + kTileSize, h); ++j)
          for (int i = x0; i < std::min(x0 + kTileSize, w); ++i) {
            VOXSTORE_ASSIGN_OR_RETURN(RayOutcome o, CastPixel(i, j, nullptr, &work));
            (void)o;
          }
      }
      work.phase2_seconds = Since(thread_start);
      return Status::Ok();
    });
    stats_.phase2_seconds = Since(start);
    return s;
  }

  Status RunHybrid() {
    auto start = Clock::now();
    BlockLists lists(image_.width, image_.height, options_.k);
    const auto phase1 = GenerateBlockLists(*volume_, rays_, options_.iso, threads_, &lists);
    for (int t = 0; t < threads_; ++t) {
      stats_.per_thread[t].phase1_seconds = phase1[t].seconds;
      stats_.per_thread[t].phase1_nodes = phase1[t].nodes_visited;
      stats_.lists_full += phase1[t].lists_full;
    }
    const std::vector<Tile> tiles = ZOrderTiles(image_.width, image_.height);
    std::vector<int64_t> weights(tiles.size(), 0);
    for (size_t n = 0; n < tiles.size(); ++n) weights[n] = TileWeight(lists, tiles[n], TileWeightRule::kNonEmptyLists);
    const std::vector<TileGroup> groups = GroupTilesByWeight(weights, threads_);
    stats_.tile_groups = static_cast<int64_t>(groups.size());
    if (options_.prefetch) volume_->cache().Prefetch(ListedBlocksInOrder(lists, tiles, volume_->grid().total()));
    stats_.phase1_seconds = Since(start);

    start = Clock::now();
    std::atomic<size_t> next{0};
    Status s = team_.Run(threads_, [&](int t) -> Status {
      const auto thread_start = Clock::now();
      RenderThreadWork& work = stats_.per_thread[t];
      for (size_t g; !team_.failed() && (g = next.fetch_add(1)) < groups.size();) {
        for (int n = groups[g].first; n < groups[g].last; ++n) {
          if (weights[n] == 0) continue;
          VOXSTORE_RETURN_IF_ERROR(CastTile(lists, tiles[n], &work));
        }
      }
      work.phase2_seconds = Since(thread_start);
      return Status::Ok();
    });
    stats_.phase2_seconds = Since(start);
    return s;
  }

  Status CastTile(const BlockLists& lists, const Tile& tile, RenderThreadWork* work) {
    for (int j = tile.y0; j < std::min(tile.y0 + kTileSize, image_.height); ++j)
      for (int i = tile.x0; i < std::min(tile.x0 + kTileSize, image_.width); ++i) {
        const int g = lists.Group(i, j);
        if (lists.List(g).empty()) continue;
        VOXSTORE_ASSIGN_OR_RETURN(RayOutcome o, CastPixel(i, j, &lists, work));
        (void)o;
      }
    return Status::Ok();
  }

  // Casts pixel (i, j)'s ray: through its group's list when `lists` is given, then (full list, or
  // no lists) through the BONO tree.
  Result<RayOutcome> CastPixel(int i, int j, const BlockLists* lists, RenderThreadWork* work) {
    const Ray ray(rays_.camera().eye, rays_.Direction(i, j));
    RayWork ray_work;
    std::optional<IsoHit> hit;
    RayOutcome outcome;
    std::span<const uint32_t> listed;
    if (lists) {
      const int g = lists->Group(i, j);
      listed = lists->List(g);
      for (uint32_t id : listed) {
        if (!tracer_.MeetsBlock(ray, id, &ray_work)) continue;
        VOXSTORE_RETURN_IF_ERROR(tracer_.TraceBlock(ray, id, &ray_work, &hit));
        if (hit) break;
      }
      outcome.resumed = !hit && lists->Full(g);
    }
    if (!lists || outcome.resumed) VOXSTORE_RETURN_IF_ERROR(tracer_.TraceVolume(ray, listed, &ray_work, &hit));
    ++work->rays;
    work->traversal_steps += ray_work.traversal_steps;
    work->intersections += ray_work.intersections;
    if (outcome.resumed) resumed_.fetch_add(1, std::memory_order_relaxed);
    if (hit) {
      outcome.hit = true;
      hits_.fetch_add(1, std::memory_order_relaxed);
      StoreHit(ray, *hit, i, j, &image_);
    }
    return outcome;
  }

  PagedVolume* volume_;
  CameraRays rays_;
  IsoRenderOptions options_;
  int threads_;
  IsoTracer tracer_;
  Image image_;
  IsoRenderStats stats_;
  ThreadTeam team_;
  std::atomic<int64_t> hits_{0}, resumed_{0};
};

}  // namespace

Result<IsoRenderResult> RenderIsosurface(PagedVolume* volume, const Camera& camera, const IsoRenderOptions& options) {
  VOXSTORE_RETURN_IF_ERROR(ValidateCamera(camera, "camera"));
  if (options.k < 0) return Status::InvalidArgument("k " + std::to_string(options.k) + ": expected >= 0");
  return Renderer(volume, camera, options, ResolveThreads(options.threads)).Run();
}

int ChooseBlockSize(const Camera& camera, const Dims& dims) {
  constexpr double kMaxPixelsPer8Block = 12;
  const CameraRays rays(camera);
  const Vec3 center{(dims.x - 1) / 2.0, (dims.y - 1) / 2.0, (dims.z - 1) / 2.0};
  const double depth = Length(center - camera.eye);
  return 8 * rays.PixelsPerVoxel(depth) > kMaxPixelsPer8Block ? 4 : 8;
}

}  // namespace voxstore::render
