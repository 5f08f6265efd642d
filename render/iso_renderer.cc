#include "render/iso_renderer.h"

#include <optional>
#include <span>
#include <vector>

#include "render/block_lists.h"
#include "render/frame_driver.h"
#include "render/iso_tracer.h"
#include "storage/base/parallel.h"

namespace voxstore::render {
namespace {

void StoreHit(const Ray& ray, const IsoHit& hit, int i, int j, Image* image) {
  const size_t p = image->Index(i, j);
  const auto rgba = ShadeHit(ray, hit);
  for (int c = 0; c < 4; ++c) image->rgba[4 * p + c] = rgba[c];
  image->depth[p] = static_cast<float>(hit.t);
}

class Renderer {
  // One thread's memo and counters, on cache lines of its own (no false sharing per ray).
  struct alignas(64) ThreadState {
    explicit ThreadState(int memo_slot_bits) : memo(memo_slot_bits) {}
    IsoBlockMemo memo;
    int64_t hits = 0, resumed = 0;
  };

 public:
  Renderer(PagedVolume* volume, const Camera& camera, const IsoRenderOptions& options, int threads)
      : volume_(volume), rays_(camera), options_(options), threads_(threads), tracer_(volume, options.iso),
        image_(camera.width, camera.height) {}

  Result<IsoRenderResult> Run() {
    FrameSpec spec{image_.width, image_.height, threads_, options_.k, TileWeightRule::kNonEmptyLists,
                   [&](BlockLists* lists) { return GenerateBlockLists(*volume_, rays_, options_.iso, threads_, lists); },
                   volume_->grid().total(), {}};
    spec.progress = options_.progress;
    if (options_.prefetch) spec.prefetch.push_back(&volume_->cache());
    threads_state_.clear();
    threads_state_.reserve(static_cast<size_t>(threads_));
    for (int t = 0; t < threads_; ++t) threads_state_.emplace_back(options_.memo_slot_bits);
    VOXSTORE_RETURN_IF_ERROR(
        RunFrame(spec, &stats_, [this](int t, int i, int j, const BlockLists* lists, RenderThreadWork* w) {
          return CastPixel(&threads_state_[static_cast<size_t>(t)], i, j, lists, w);
        }));
    int64_t hits = 0;
    for (const RenderThreadWork& w : stats_.per_thread) stats_.intersections += w.intersections;
    for (const ThreadState& t : threads_state_) {
      hits += t.hits;
      stats_.resumed_rays += t.resumed;
    }
    stats_.rays_without_hit = stats_.rays - hits;
    return IsoRenderResult{std::move(image_), std::move(stats_)};
  }

 private:
  // Casts pixel (i, j)'s ray: through its group's list when `lists` is given, then (full list, or
  // no lists) through the BONO tree.
  Status CastPixel(ThreadState* thread, int i, int j, const BlockLists* lists, RenderThreadWork* work) {
    const Ray ray(rays_.camera().eye, rays_.Direction(i, j));
    IsoBlockMemo* memo = &thread->memo;
    RayWork ray_work;
    std::optional<IsoHit> hit;
    bool resumed = false;
    std::span<const uint32_t> listed;
    if (lists) {
      const int g = lists->Group(i, j);
      listed = lists->List(g);
      for (uint32_t id : listed) {
        VOXSTORE_RETURN_IF_ERROR(tracer_.TraceBlock(ray, id, memo, &ray_work, &hit));
        if (hit) break;
      }
      resumed = !hit && lists->Full(g);
    }
    if (!lists || resumed) VOXSTORE_RETURN_IF_ERROR(tracer_.TraceVolume(ray, listed, memo, &ray_work, &hit));
    ++work->rays;
    work->traversal_steps += ray_work.traversal_steps;
    work->intersections += ray_work.intersections;
    if (resumed) ++thread->resumed;
    if (hit) {
      ++thread->hits;
      StoreHit(ray, *hit, i, j, &image_);
    }
    return Status::Ok();
  }

  PagedVolume* volume_;
  CameraRays rays_;
  IsoRenderOptions options_;
  int threads_;
  IsoTracer tracer_;
  std::vector<ThreadState> threads_state_;  // indexed by RunFrame's thread index
  Image image_;
  IsoRenderStats stats_;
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
