#include "render/dvr_renderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "render/block_discrimination.h"
#include "render/block_lists.h"
#include "render/dvr_tracer.h"
#include "render/frame_driver.h"
#include "render/transfer_function_preintegration.h"
#include "storage/base/parallel.h"

namespace voxstore::render {
namespace {

Status CheckOptions(const DvrVolume& volume, const TransferFunction& tf, const DvrRenderOptions& o) {
  if (!(o.step > 0) || !std::isfinite(o.step)) return Status::InvalidArgument("step: expected a number > 0");
  if (!(o.ert > 0 && o.ert <= 1)) return Status::InvalidArgument("ert: expected a number in (0, 1]");
  if (!(o.epsilon >= 0)) return Status::InvalidArgument("epsilon: expected a number >= 0");
  if (o.k < 0) return Status::InvalidArgument("k " + std::to_string(o.k) + ": expected >= 0");
  if (o.value_bins < 1 || o.gradient_bins < 1) return Status::InvalidArgument("discrimination bins: expected >= 1");
  if (o.preintegrate && tf.two_d()) {
    return Status::Unsupported("preintegrate: needs a 1d transfer function (pre-integration is 1D)");
  }
  if (tf.uses_gradient() && !volume.gradient) {
    return Status::InvalidArgument("2d transfer function: needs the gradient-magnitude volume");
  }
  if (volume.gradient && volume.gradient->bono().nodes().size() != volume.values->bono().nodes().size()) {
    return Status::InvalidArgument("gradient volume: its block grid differs from the value volume's");
  }
  return Status::Ok();
}

class DvrRenderer {
  // One thread's memo and counters, on cache lines of its own (no false sharing per ray).
  struct alignas(64) ThreadState {
    explicit ThreadState(int memo_slot_bits) : memo(memo_slot_bits) {}
    DvrBlockMemo memo;
    int64_t visible = 0, resumed = 0, terminated = 0, beyond = 0;
  };

 public:
  DvrRenderer(const DvrVolume& volume, const Camera& camera, const TransferFunction& tf,
              const DvrRenderOptions& options, int threads)
      : volume_(volume), rays_(camera), tf_(tf), options_(options), threads_(threads),
        discrimination_(tf, volume.values->bono().root().range,
                        volume.gradient && tf.uses_gradient() ? volume.gradient->bono().root().range
                                                              : index::ValueRange{0, 0},
                        options.epsilon, options.value_bins, options.gradient_bins),
        image_(camera.width, camera.height) {
    if (options.preintegrate) {
      const index::ValueRange r = volume.values->bono().root().range;
      preintegrated_.emplace(tf, r.vmin, r.vmax);
    }
    DvrFrame frame{&tf_, preintegrated_ ? &*preintegrated_ : nullptr, &discrimination_, options.step, options.ert,
                   options.shading};
    tracer_ = std::make_unique<DvrTracer>(volume.values, tf.uses_gradient() ? volume.gradient : nullptr, frame);
  }

  Result<DvrRenderResult> Run() {
    FrameSpec spec{image_.width, image_.height, threads_, options_.k, TileWeightRule::kListSizes,
                   [&](BlockLists* lists) {
                     return GenerateBlockLists(
                         *volume_.values, rays_,
                         [&](uint32_t n) { return tracer_->ClassifyBonoNode(n) != BlockClass::kTransparent; },
                         threads_, lists);
                   },
                   volume_.values->grid().total(), {}, /*cast_groups=*/true};
    spec.progress = options_.progress;
    if (options_.prefetch) {
      if (tf_.uses_gradient()) spec.prefetch.push_back(&volume_.gradient->cache());
      spec.prefetch.push_back(&volume_.values->cache());
    }
    threads_state_.clear();
    threads_state_.reserve(static_cast<size_t>(threads_));
    for (int t = 0; t < threads_; ++t) threads_state_.emplace_back(options_.memo_slot_bits);
    VOXSTORE_RETURN_IF_ERROR(
        RunFrame(spec, &stats_, [this](int t, int i, int j, const BlockLists* lists, DvrThreadWork* w) {
          ThreadState* thread = &threads_state_[static_cast<size_t>(t)];
          return lists ? CastGroup(thread, i, j, *lists, w) : CastPixel(thread, i, j, w);
        }));
    int64_t visible = 0;
    for (const DvrThreadWork& w : stats_.per_thread) stats_.composition_steps += w.composition_steps;
    for (const ThreadState& t : threads_state_) {
      visible += t.visible;
      stats_.resumed_rays += t.resumed;
      stats_.early_terminated += t.terminated;
      stats_.composition_steps_beyond_k += t.beyond;
    }
    stats_.rays_without_hit = stats_.rays - visible;
    return DvrRenderResult{std::move(image_), std::move(stats_)};
  }

 private:
  // Baseline (k = 0): composites pixel (i, j)'s ray through the BONO tree.
  Status CastPixel(ThreadState* thread, int i, int j, DvrThreadWork* work) {
    const Ray ray(rays_.camera().eye, rays_.Direction(i, j));
    DvrRayState state;
    DvrRayWork ray_work;
    VOXSTORE_RETURN_IF_ERROR(tracer_->TraceVolume(ray, {}, &thread->memo, &state, &ray_work));
    FinishRay(thread, i, j, state, ray_work, work);
    return Status::Ok();
  }

  // Hybrid: composites the rays of the 2 × 2 group whose first pixel is (i, j) through the
  // group's list together, then (full list) each unfinished ray through the BONO tree, skipping
  // the listed blocks.
  Status CastGroup(ThreadState* thread, int i, int j, const BlockLists& lists, DvrThreadWork* work) {
    const Vec3 eye = rays_.camera().eye;
    const int w = rays_.camera().width, h = rays_.camera().height;
    // Lanes outside the image repeat an inside pixel's ray and stay out of group.lanes.
    const std::array<Ray, 4> rays = {Ray(eye, rays_.Direction(i, j)), Ray(eye, rays_.Direction(std::min(i + 1, w - 1), j)),
                                     Ray(eye, rays_.Direction(i, std::min(j + 1, h - 1))),
                                     Ray(eye, rays_.Direction(std::min(i + 1, w - 1), std::min(j + 1, h - 1)))};
    DvrRayGroup group;
    group.SetRays(rays);
    for (int r = 0; r < 4; ++r) {
      if (i + (r & 1) < w && j + (r >> 1) < h) group.lanes |= 1 << r;
    }
    const int g = lists.Group(i, j);
    const std::span<const uint32_t> listed = lists.List(g);
    for (uint32_t id : listed) {
      VOXSTORE_RETURN_IF_ERROR(tracer_->TraceGroupBlock(id, &thread->memo, &group));
    }
    for (int r = 0; r < 4; ++r) {
      if (!((group.lanes >> r) & 1)) continue;
      DvrRayState& state = group.states[r];
      DvrRayWork& ray_work = group.work[r];
      if (!state.done && lists.Full(g)) {
        const int64_t before = ray_work.composition_steps;
        VOXSTORE_RETURN_IF_ERROR(tracer_->TraceVolume(rays[r], listed, &thread->memo, &state, &ray_work));
        ++thread->resumed;
        thread->beyond += ray_work.composition_steps - before;
      }
      FinishRay(thread, i + (r & 1), j + (r >> 1), state, ray_work, work);
    }
    return Status::Ok();
  }

  // Counts pixel (i, j)'s ray and writes its colour.
  void FinishRay(ThreadState* thread, int i, int j, const DvrRayState& state, const DvrRayWork& ray_work,
                 DvrThreadWork* work) {
    ++work->rays;
    work->traversal_steps += ray_work.traversal_steps;
    work->composition_steps += ray_work.composition_steps;
    if (state.done) ++thread->terminated;
    if (state.alpha > 0) {
      ++thread->visible;
      const size_t p = image_.Index(i, j);
      for (int c = 0; c < 3; ++c) image_.rgba[4 * p + c] = static_cast<float>(state.rgb[c]);
      image_.rgba[4 * p + 3] = static_cast<float>(state.alpha);
      image_.depth[p] = static_cast<float>(state.first_t);
    }
  }

  DvrVolume volume_;
  CameraRays rays_;
  const TransferFunction& tf_;
  DvrRenderOptions options_;
  int threads_;
  BlockDiscrimination discrimination_;
  std::optional<PreintegratedTransferFunction> preintegrated_;
  std::unique_ptr<DvrTracer> tracer_;
  std::vector<ThreadState> threads_state_;  // indexed by RunFrame's thread index
  Image image_;
  DvrRenderStats stats_;
};

}  // namespace

Result<DvrRenderResult> RenderVolumeDvr(const DvrVolume& volume, const Camera& camera, const TransferFunction& tf,
                                        const DvrRenderOptions& options) {
  VOXSTORE_RETURN_IF_ERROR(ValidateCamera(camera, "camera"));
  if (!volume.values) return Status::InvalidArgument("dvr: no value volume");
  VOXSTORE_RETURN_IF_ERROR(CheckOptions(volume, tf, options));
  return DvrRenderer(volume, camera, tf, options, ResolveThreads(options.threads)).Run();
}

}  // namespace voxstore::render
