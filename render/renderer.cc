// The public Renderer (voxstore/render.h): a Step's paged volumes, opened on first use and kept
// between frames, around the two ray casters.
#include <algorithm>
#include <array>
#include <mutex>
#include <utility>

#include "render/dvr_renderer.h"
#include "render/gradient.h"
#include "render/iso_renderer.h"
#include "render/paged_volume.h"
#include "render/render_budget.h"
#include "render/transfer_function.h"
#include "storage/base/parallel.h"
#include "voxstore/render.h"

namespace voxstore {
namespace {

using render::PagedVolume;

// A cache's counters and its source's file bytes, to report one frame's share.
struct CacheCounters {
  render::BlockCacheStats cache;
  std::optional<uint64_t> file_bytes;
};

CacheCounters ReadCounters(PagedVolume& volume) {
  return {volume.cache().stats(), volume.source().BytesReadFromFiles()};
}

void AddCacheDelta(PagedVolume& volume, const CacheCounters& before, FrameStats::Cache* out) {
  const CacheCounters after = ReadCounters(volume);
  out->hits += after.cache.hits - before.cache.hits;
  out->misses += after.cache.misses - before.cache.misses;
  out->prefetched += after.cache.prefetched - before.cache.prefetched;
  out->evictions += after.cache.evictions - before.cache.evictions;
  out->bytes_read += after.cache.bytes_read - before.cache.bytes_read;
  if (after.file_bytes && before.file_bytes) {
    out->file_bytes_read = out->file_bytes_read.value_or(0) + (*after.file_bytes - *before.file_bytes);
  }
}

// The fields both casters' statistics share.
template <typename ThreadWork>
void CopyFrameStats(const render::FrameStats<ThreadWork>& s, FrameStats* out) {
  out->phase1_seconds = s.phase1_seconds;
  out->phase2_seconds = s.phase2_seconds;
  out->total_seconds = s.total_seconds;
  out->rays = s.rays;
  out->rays_without_hit = s.rays_without_hit;
  out->resumed_rays = s.resumed_rays;
  out->traversal_steps = s.traversal_steps;
  out->lists_full = s.lists_full;
  out->tile_groups = s.tile_groups;
  for (const ThreadWork& w : s.per_thread) {
    FrameThreadStats t;
    t.rays = w.rays;
    t.traversal_steps = w.traversal_steps;
    t.phase1_nodes = w.phase1_nodes;
    t.phase1_seconds = w.phase1_seconds;
    t.phase2_seconds = w.phase2_seconds;
    out->per_thread.push_back(t);
  }
}

Status CheckBlockSize(int b) {
  if (b == 0 || b == 4 || b == 8) return Status::Ok();
  return Status::InvalidArgument("block size " + std::to_string(b) + ": expected 0 (auto), 4 or 8");
}

Status CheckThreads(int threads) {
  if (threads >= 0) return Status::Ok();
  return Status::InvalidArgument("threads " + std::to_string(threads) + ": expected >= 0 (0 = every core)");
}

Status CheckK(int k) {
  if (k >= 0) return Status::Ok();
  return Status::InvalidArgument("k " + std::to_string(k) + ": expected >= 0");
}

class StepRenderer final : public Renderer {
 public:
  StepRenderer(std::shared_ptr<const Step> step, const RendererOptions& options)
      : step_(std::move(step)), options_(options) {}

  const VolumeInfo& info() const override { return step_->info(); }

  int IsosurfaceBlockSize(const Camera& camera, const IsosurfaceOptions& options) const override {
    return options.block_size != 0 ? options.block_size : render::ChooseBlockSize(camera, info().dims);
  }

  Result<Frame> RenderIsosurface(const Camera& camera, const IsosurfaceOptions& options, Progress* progress) override {
    VOXSTORE_RETURN_IF_ERROR(ValidateCamera(camera, "camera"));
    VOXSTORE_RETURN_IF_ERROR(ValidateIsovalue(options.iso, info().type));
    VOXSTORE_RETURN_IF_ERROR(CheckK(options.k));
    VOXSTORE_RETURN_IF_ERROR(CheckBlockSize(options.block_size));
    VOXSTORE_RETURN_IF_ERROR(CheckThreads(options.threads));
    const int b = IsosurfaceBlockSize(camera, options), threads = ResolveThreads(options.threads);
    std::lock_guard<std::mutex> lock(mu_);
    ResetPeaks();
    VOXSTORE_ASSIGN_OR_RETURN(PagedVolume * volume, Values(b));
    const CacheCounters before = ReadCounters(*volume);
    render::IsoRenderOptions iso{options.iso, options.k, threads, /*prefetch=*/true, progress};
    iso.memo_slot_bits = PlanMemory(threads, volume->cache().BlockBytes());
    VOXSTORE_ASSIGN_OR_RETURN(render::IsoRenderResult result, render::RenderIsosurface(volume, camera, iso));
    Frame frame{std::move(result.image), Describe("iso", camera, options.k, b, threads, *volume)};
    CopyFrameStats(result.stats, &frame.stats);
    frame.stats.intersections = result.stats.intersections;
    for (size_t t = 0; t < frame.stats.per_thread.size(); ++t) {
      frame.stats.per_thread[t].intersections = result.stats.per_thread[t].intersections;
    }
    AddCacheDelta(*volume, before, &frame.stats.cache);
    frame.stats.cache.resident_bytes = ResidentBytes();
    frame.stats.cache.peak_bytes = PeakBytes();
    return frame;
  }

  Result<Frame> RenderDvr(const Camera& camera, const TransferFunction& tf, const DvrOptions& options,
                          Progress* progress) override {
    VOXSTORE_RETURN_IF_ERROR(ValidateCamera(camera, "camera"));
    VOXSTORE_RETURN_IF_ERROR(CheckK(options.k));
    VOXSTORE_RETURN_IF_ERROR(CheckBlockSize(options.block_size));
    VOXSTORE_RETURN_IF_ERROR(CheckThreads(options.threads));
    const int b = options.block_size != 0 ? options.block_size : render::kDvrBlockSize;
    const int threads = ResolveThreads(options.threads);
    std::lock_guard<std::mutex> lock(mu_);
    ResetPeaks();
    VOXSTORE_ASSIGN_OR_RETURN(PagedVolume * values, Values(b));
    PagedVolume* gradient = nullptr;
    size_t slot_bytes = values->cache().BlockBytes();  // a DVR memo slot pins its gradient block too
    if (tf.uses_gradient()) {
      PlanMemory(threads, slot_bytes);  // for the pass over the blocks that opening may make
      VOXSTORE_ASSIGN_OR_RETURN(gradient, Gradient(b, threads));
      slot_bytes += gradient->cache().BlockBytes();
    }
    const CacheCounters values_before = ReadCounters(*values);
    const CacheCounters gradient_before = gradient ? ReadCounters(*gradient) : CacheCounters{};
    render::DvrRenderOptions dvr;
    dvr.step = options.step;
    dvr.ert = options.ert;
    dvr.epsilon = options.epsilon;
    dvr.k = options.k;
    dvr.threads = threads;
    dvr.preintegrate = options.preintegrate;
    dvr.shading = options.shading;
    dvr.progress = progress;
    dvr.memo_slot_bits = PlanMemory(threads, slot_bytes);
    VOXSTORE_ASSIGN_OR_RETURN(render::DvrRenderResult result,
                              render::RenderVolumeDvr({values, gradient}, camera, tf.internal(), dvr));
    Frame frame{std::move(result.image), Describe("dvr", camera, options.k, b, threads, *values)};
    CopyFrameStats(result.stats, &frame.stats);
    frame.stats.composition_steps = result.stats.composition_steps;
    frame.stats.composition_steps_beyond_k = result.stats.composition_steps_beyond_k;
    frame.stats.early_terminated = result.stats.early_terminated;
    frame.stats.esl_efficiency = result.stats.EslEfficiency();
    for (size_t t = 0; t < frame.stats.per_thread.size(); ++t) {
      frame.stats.per_thread[t].composition_steps = result.stats.per_thread[t].composition_steps;
    }
    AddCacheDelta(*values, values_before, &frame.stats.cache);
    if (gradient) AddCacheDelta(*gradient, gradient_before, &frame.stats.cache);
    frame.stats.cache.resident_bytes = ResidentBytes();
    frame.stats.cache.peak_bytes = PeakBytes();
    return frame;
  }

 private:
  static FrameStats Describe(const char* mode, const Camera& camera, int k, int b, int threads,
                             const PagedVolume& volume) {
    FrameStats s;
    s.mode = mode;
    s.width = camera.width;
    s.height = camera.height;
    s.k = k;
    s.block_size = b;
    s.threads = threads;
    s.bono_bytes = static_cast<int64_t>(volume.bono().SerializedBytes(volume.source().type()));
    s.stored_spatial_index = volume.stored_index() != nullptr;
    return s;
  }

  static size_t Slot(int b) { return b == 4 ? 0 : 1; }

  // REQUIRES: mu_ held. The values in blocks of b, opened on first use.
  Result<PagedVolume*> Values(int b) {
    std::unique_ptr<PagedVolume>& volume = values_[Slot(b)];
    if (!volume) {
      VOXSTORE_ASSIGN_OR_RETURN(volume, render::OpenStepPagedVolume(*step_, b, 0));
    }
    return volume.get();
  }

  // REQUIRES: mu_ held. The gradient magnitudes of the values in blocks of b, opened on first use
  // (with `threads` threads for what opening computes).
  Result<PagedVolume*> Gradient(int b, int threads) {
    std::unique_ptr<PagedVolume>& volume = gradients_[Slot(b)];
    if (!volume) {
      VOXSTORE_ASSIGN_OR_RETURN(PagedVolume * values, Values(b));
      VOXSTORE_ASSIGN_OR_RETURN(volume, render::OpenGradientVolume(values, 0, threads));
    }
    return volume.get();
  }

  // REQUIRES: mu_ held. The volumes opened so far.
  std::vector<PagedVolume*> OpenVolumes() const {
    std::vector<PagedVolume*> open;
    for (const auto* volumes : {&values_, &gradients_}) {
      for (const auto& v : *volumes) {
        if (v) open.push_back(v.get());
      }
    }
    return open;
  }

  // REQUIRES: mu_ held. Sets every open cache's budget for a frame of `threads` threads whose memo
  // slots pin `slot_bytes` each (render_budget.h); returns the memos' slot bits.
  int PlanMemory(int threads, size_t slot_bytes) {
    const std::vector<PagedVolume*> open = OpenVolumes();
    size_t block_bytes = 0;
    for (PagedVolume* v : open) block_bytes = std::max(block_bytes, v->cache().BlockBytes());
    const render::RenderMemoryPlan plan =
        render::PlanRenderMemory(options_.memory_budget, threads, slot_bytes, block_bytes, open.size());
    for (PagedVolume* v : open) v->cache().SetBudget(plan.cache_bytes);
    return plan.memo_slot_bits;
  }

  // REQUIRES: mu_ held. A frame's peak starts from what the caches hold.
  void ResetPeaks() {
    for (PagedVolume* v : OpenVolumes()) v->cache().ResetPeakLiveBytes();
  }

  // REQUIRES: mu_ held. The sum of the caches' peaks (at least their peak together).
  uint64_t PeakBytes() const {
    uint64_t bytes = 0;
    for (PagedVolume* v : OpenVolumes()) bytes += v->cache().peak_live_bytes();
    return bytes;
  }

  // REQUIRES: mu_ held.
  uint64_t ResidentBytes() const {
    uint64_t bytes = 0;
    for (PagedVolume* v : OpenVolumes()) bytes += v->cache().resident_bytes();
    return bytes;
  }

  const std::shared_ptr<const Step> step_;
  const RendererOptions options_;
  std::mutex mu_;  // one frame at a time; guards the volumes
  std::array<std::unique_ptr<PagedVolume>, 2> values_;     // blocks of 4 and 8
  std::array<std::unique_ptr<PagedVolume>, 2> gradients_;  // over values_ of the same slot
};

}  // namespace

Result<std::unique_ptr<Renderer>> Renderer::Open(std::shared_ptr<const Step> step, const RendererOptions& options) {
  if (!step) return Status::InvalidArgument("Renderer::Open: no step");
  return std::unique_ptr<Renderer>(std::make_unique<StepRenderer>(std::move(step), options));
}

}  // namespace voxstore
