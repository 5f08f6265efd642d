#include "render/dvr_renderer.h"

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
                   volume_.values->grid().total(), {}};
    if (options_.prefetch) {
      if (tf_.uses_gradient()) spec.prefetch.push_back(&volume_.gradient->cache());
      spec.prefetch.push_back(&volume_.values->cache());
    }
    threads_state_ = std::vector<ThreadState>(static_cast<size_t>(threads_));
    VOXSTORE_RETURN_IF_ERROR(
        RunFrame(spec, &stats_, [this](int t, int i, int j, const BlockLists* lists, DvrThreadWork* w) {
          return CastPixel(&threads_state_[static_cast<size_t>(t)], i, j, lists, w);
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
  // Composites pixel (i, j)'s ray: through its group's list when `lists` is given, then (full list,
  // or no lists) through the BONO tree.
  Status CastPixel(ThreadState* thread, int i, int j, const BlockLists* lists, DvrThreadWork* work) {
    const Ray ray(rays_.camera().eye, rays_.Direction(i, j));
    DvrBlockMemo* memo = &thread->memo;
    DvrRayState state;
    DvrRayWork ray_work;
    std::span<const uint32_t> listed;
    bool resume = true;
    if (lists) {
      const int g = lists->Group(i, j);
      listed = lists->List(g);
      for (uint32_t id : listed) {
        if (state.done) break;
        VOXSTORE_RETURN_IF_ERROR(tracer_->TraceBlock(ray, id, memo, &state, &ray_work));
      }
      resume = !state.done && lists->Full(g);
    }
    if (resume) {
      const int64_t before = ray_work.composition_steps;
      VOXSTORE_RETURN_IF_ERROR(tracer_->TraceVolume(ray, listed, memo, &state, &ray_work));
      if (lists) {
        ++thread->resumed;
        thread->beyond += ray_work.composition_steps - before;
      }
    }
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
    return Status::Ok();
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
