// Rendering a Step (voxstore/store.h): isosurfaces by hybrid ray casting (dissertation ch. 5) and
// direct volume rendering with 1D or 2D transfer functions (ch. 6), into an Image with depth
// (voxstore/image.h), through a Camera (voxstore/camera.h).
//
//   auto renderer = voxstore::Renderer::Open(step, {.memory_budget = 512 << 20});
//   voxstore::Camera camera = voxstore::MakeViewCamera(voxstore::ViewKind::kFar, 45, 22.5,
//                                                      step->info().dims, 1024, 1024);
//   auto frame = (*renderer)->RenderIsosurface(camera, {.iso = 128});
//   voxstore::Status s = voxstore::WriteImage(voxstore::DefaultFileSystem(), "iso.png", frame->image);
//
// A Renderer pages the step's blocks from the store into caches it keeps between frames, so the
// frames after the first read only what the new view adds. Every k, block size and thread count
// gives the same image (render/README.md, "Decisions"): the options below trade speed only.
// Errors are one line: kInvalidArgument for a bad camera, isovalue or option; kCorruption naming a
// damaged file; kCancelled when the Progress asked to stop (the frame is then dropped).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "voxstore/camera.h"
#include "voxstore/image.h"
#include "voxstore/progress.h"
#include "voxstore/scalar_type.h"
#include "voxstore/status.h"
#include "voxstore/store.h"
#include "voxstore/volume_info.h"

namespace voxstore {

namespace render {
class TransferFunction;
}

// DVR's optical properties: value (and, for 2D functions, gradient magnitude) → colour and opacity
// per voxel of path length. The JSON format and the presets are in render/README.md ("Transfer
// functions"). Immutable; cheap to copy (shared); thread-safe.
class TransferFunction {
 public:
  // Parses the JSON text; errors name `what` (a file name) and the field.
  static Result<TransferFunction> FromJson(std::string_view json, const std::string& what);
  // A built-in preset by name (PresetNames()) for samples of `type`: the CT presets (ct-bone,
  // ct-skin) are defined in Hounsfield units and moved to HounsfieldOffset(type). kNotFound listing
  // the names otherwise.
  static Result<TransferFunction> Preset(std::string_view name, ScalarType type);
  static std::vector<std::string> PresetNames();

  // Whether it depends on the gradient magnitude (2D): the renderer then pages gradient blocks too.
  bool uses_gradient() const;
  // The renderer's own form.
  const render::TransferFunction& internal() const { return *function_; }

 private:
  explicit TransferFunction(std::shared_ptr<const render::TransferFunction> function);
  std::shared_ptr<const render::TransferFunction> function_;
};

// The sample value of 0 HU that the CT presets assume for samples of `type`: 1024 for unsigned
// ones (uint8, uint16: air, −1000 HU, cannot be stored, so CT is kept as HU + 1024, as in the
// Visible Human CT volumes), 0 for signed ones (int16, float32: DICOM and NIfTI rescaled to HU).
double HounsfieldOffset(ScalarType type);

// Block size 0 = auto: isosurfaces pick 4 for close views and 8 otherwise (§5.3.2), DVR always 8.
struct IsosurfaceOptions {
  double iso = 0;      // λ: the surface where the trilinear field crosses it (inside: value >= λ)
  int k = 22;          // block list bound per 2 × 2 pixels (§5.6.2); 0 = the octree ray caster
  int block_size = 0;  // 0 (auto), 4 or 8
  int threads = 0;     // 0 = every hardware thread
};

struct DvrOptions {
  double step = 0.5;          // Δt: samples at t = i·Δt from the eye (voxels)
  double ert = 0.99;          // early ray termination once the opacity reaches it; 1 = off
  double epsilon = 0;         // opacity under which blocks count as transparent; 0 keeps the image exact
  int k = 55;                 // block list bound per 2 × 2 pixels (§6.2.2); 0 = the baseline caster
  int block_size = 0;         // 0 (auto = 8), 4 or 8
  bool preintegrate = false;  // pre-integrated 1D transfer function (§2.2.5); not with 2D functions
  bool shading = false;       // gradient (headlight) shading
  int threads = 0;            // 0 = every hardware thread
};

struct RendererOptions {
  // Bytes of blocks the renderer keeps alive at once: each frame thread's memo of recently used
  // blocks (at most half of it), the blocks the threads have in use, and the caches (one per block
  // size of values rendered so far, and the gradient magnitudes once a 2D transfer function is),
  // which share the rest evenly. A budget below the working minimum (about ten blocks per thread)
  // keeps only that; frames stay the same at any budget (FrameStats::Cache::peak_bytes says what a
  // frame held).
  size_t memory_budget = size_t{1} << 30;
};

// One thread's share of a frame.
struct FrameThreadStats {
  int64_t rays = 0;
  int64_t traversal_steps = 0;  // BONO and octree nodes visited in Phase II
  int64_t intersections = 0;    // iso: exact ray–cell intersections
  int64_t composition_steps = 0;  // DVR: samples composited
  int64_t phase1_nodes = 0;     // BONO nodes projected in Phase I
  double phase1_seconds = 0, phase2_seconds = 0;
};

// What a frame did. The cache figures are this frame's (not the renderer's lifetime).
struct FrameStats {
  std::string mode;  // "iso" or "dvr"
  int width = 0, height = 0, k = 0, block_size = 0, threads = 0;
  double phase1_seconds = 0, phase2_seconds = 0, total_seconds = 0;
  int64_t rays = 0;              // rays cast (hybrid: pixels with a non-empty block list)
  int64_t rays_without_hit = 0;  // iso: no surface; DVR: nothing with opacity > 0
  int64_t resumed_rays = 0;      // continued through the BONO tree after a full list
  int64_t traversal_steps = 0;
  int64_t lists_full = 0;        // block lists that reached k
  int64_t tile_groups = 0;       // Phase II jobs
  int64_t intersections = 0;     // iso
  int64_t composition_steps = 0, composition_steps_beyond_k = 0, early_terminated = 0;  // DVR
  double esl_efficiency = 0;     // DVR: composition / (composition + traversal) steps (Table 6.3)
  int64_t bono_bytes = 0;        // the BONO tree's serialized size
  bool stored_spatial_index = false;  // BONO tree and octrees read from the step (else built)
  struct Cache {
    int64_t hits = 0, misses = 0, prefetched = 0, evictions = 0;
    uint64_t bytes_read = 0;                    // block bytes paged in
    std::optional<uint64_t> file_bytes_read;    // bytes read from the store's files, where known
    uint64_t resident_bytes = 0;  // what all the renderer's caches hold after the frame (<= the budget)
    uint64_t peak_bytes = 0;      // the most bytes of blocks alive during the frame (cached, memoised or
                                  // in use; the sum of each cache's peak)
  } cache;
  std::vector<FrameThreadStats> per_thread;
};

// The statistics as one JSON object (the keys of `voxstore render --json`, README.md).
std::string FrameStatsToJson(const FrameStats& stats);

struct Frame {
  Image image;
  FrameStats stats;
};

// Renders one Step. Keeps the Step alive and its blocks cached between frames.
// Thread safety: one frame at a time; calls from several threads are serialised. Renderers of the
// same Step share nothing but the Step.
class Renderer {
 public:
  // Reads nothing yet: the first frame opens what its mode and block size need.
  static Result<std::unique_ptr<Renderer>> Open(std::shared_ptr<const Step> step, const RendererOptions& options = {});
  virtual ~Renderer() = default;

  virtual const VolumeInfo& info() const = 0;
  // The block size the options' 0 (auto) picks for this camera.
  virtual int IsosurfaceBlockSize(const Camera& camera, const IsosurfaceOptions& options) const = 0;

  // `progress` (may be null) is told the frame's tiles and may cancel it.
  virtual Result<Frame> RenderIsosurface(const Camera& camera, const IsosurfaceOptions& options,
                                         Progress* progress = nullptr) = 0;
  virtual Result<Frame> RenderDvr(const Camera& camera, const TransferFunction& tf, const DvrOptions& options,
                                  Progress* progress = nullptr) = 0;
};

}  // namespace voxstore
