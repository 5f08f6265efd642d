// voxstore render: isosurface ray casting (--mode iso) or direct volume rendering with a 1D/2D
// transfer function (--mode dvr) of a stored time step (or of an input volume) into a PNG or
// OpenEXR image, with the renderer's statistics on --stats / --json (DESIGN.md).
#include <functional>
#include <nlohmann/json.hpp>
#include <ostream>
#include <utility>
#include <vector>

#include "render/block_source.h"
#include "render/dvr_renderer.h"
#include "render/gradient.h"
#include "render/iso_renderer.h"
#include "render/paged_volume.h"
#include "render/transfer_function.h"
#include "storage/base/parallel.h"
#include "tools/cli_values.h"
#include "tools/command.h"
#include "tools/format.h"
#include "tools/render_volume.h"
#include "tools/source_options.h"
#include "tools/terminal_progress.h"

namespace voxstore::tools {

namespace po = boost::program_options;

namespace {

struct RenderArgs {
  std::string store, mode = "iso", camera, view, size, out, block = "auto", cache_budget = "1G", tf;
  int64_t timestep = -1;
  double iso = 0, phi = 45, theta = 22.5, step = 0.5, ert = 0.99, epsilon = 0;
  int k = 22, threads = 0, repeat = 1;
  bool stats = false, json = false, preintegrate = false, shading = false;
  SourceArgs source;
};

// Where the blocks come from: a time step's directory, or block files built from --input in memory.
struct VolumeOrigin {
  VolumeInfo info;
  FileSystem* fs = nullptr;
  std::string dir;
  std::unique_ptr<FileSystem> scratch;  // holds the block files built from --input
  std::unique_ptr<VolumeSource> input;
  std::shared_ptr<const Step> step;  // with --store
};

Result<VolumeOrigin> OpenOrigin(const RenderArgs& a, CommandContext& ctx) {
  VolumeOrigin origin;
  if (!a.store.empty()) {
    if (!a.source.input.empty()) return Status::InvalidArgument("--store and --input: give one of them");
    if (a.timestep < 0) return Status::InvalidArgument("--timestep: required with --store");
    VOXSTORE_ASSIGN_OR_RETURN(origin.step, OpenStoreStep(ctx.fs, a.store, a.timestep));
    origin.info = origin.step->info();
    origin.fs = ctx.fs;
    return origin;
  }
  VOXSTORE_ASSIGN_OR_RETURN(SourceSpec spec, MakeSourceSpec(a.source));
  VOXSTORE_ASSIGN_OR_RETURN(origin.input, OpenVolumeSource(ctx.fs, spec));
  origin.info = origin.input->info();
  origin.scratch = NewMemoryFileSystem();
  origin.fs = origin.scratch.get();
  origin.dir = "blocks";
  return origin;
}

Result<render::Camera> MakeCamera(const RenderArgs& a, const Dims& dims, CommandContext& ctx) {
  if (a.camera.empty() == a.view.empty()) return Status::InvalidArgument("--camera or --view: give exactly one");
  render::Camera camera;
  if (!a.camera.empty()) {
    VOXSTORE_ASSIGN_OR_RETURN(std::string text, ReadFileToString(ctx.fs, a.camera));
    VOXSTORE_ASSIGN_OR_RETURN(camera, render::ParseCameraJson(text, a.camera));
  } else {
    VOXSTORE_ASSIGN_OR_RETURN(render::ViewKind kind, render::ParseViewKind(a.view));
    camera = render::MakeViewCamera(kind, a.phi, a.theta, dims, 512, 512);
  }
  if (!a.size.empty()) {
    int w = 0, h = 0;
    char x = 0, extra = 0;
    if (std::sscanf(a.size.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X')) {
      return Status::InvalidArgument("--size " + a.size + ": expected WxH, e.g. 1024x1024");
    }
    camera.width = w;
    camera.height = h;
  }
  VOXSTORE_RETURN_IF_ERROR(render::ValidateCamera(camera, a.camera.empty() ? "camera" : a.camera));
  return camera;
}

// What both modes report: the frame, its times and counters, per-thread work (with the mode's own
// per-thread counter `counter`), the block cache and the BONO tree.
template <typename ThreadWork>
nlohmann::json FrameStatsJson(const RenderArgs& a, const render::Camera& camera, int b, int threads,
                              const render::FrameStats<ThreadWork>& s, const char* counter,
                              int64_t ThreadWork::*counter_field, const render::PagedVolume& volume,
                              const std::vector<double>& frame_seconds) {
  nlohmann::json per_thread = nlohmann::json::array();
  for (const ThreadWork& w : s.per_thread) {
    per_thread.push_back({{"rays", w.rays},
                          {"traversal_steps", w.traversal_steps},
                          {counter, w.*counter_field},
                          {"phase1_nodes", w.phase1_nodes},
                          {"phase1_seconds", w.phase1_seconds},
                          {"phase2_seconds", w.phase2_seconds}});
  }
  const auto cache = const_cast<render::PagedVolume&>(volume).cache().stats();
  nlohmann::json cache_json = {{"hits", cache.hits},         {"misses", cache.misses},
                               {"prefetched", cache.prefetched}, {"evictions", cache.evictions},
                               {"bytes_read", cache.bytes_read}};
  if (auto file_bytes = volume.source().BytesReadFromFiles()) cache_json["file_bytes_read"] = *file_bytes;
  return {{"width", camera.width},
          {"height", camera.height},
          {"k", a.k},
          {"block_size", b},
          {"threads", threads},
          {"seconds", {{"phase1", s.phase1_seconds}, {"phase2", s.phase2_seconds}, {"total", s.total_seconds}}},
          {"frame_seconds", frame_seconds},
          {"rays", s.rays},
          {"rays_without_hit", s.rays_without_hit},
          {"resumed_rays", s.resumed_rays},
          {"traversal_steps", s.traversal_steps},
          {"lists_full", s.lists_full},
          {"tile_groups", s.tile_groups},
          {"bono_bytes", volume.bono().SerializedBytes(volume.source().type())},
          {"spatial_index", volume.stored_index() != nullptr ? "stored" : "built"},
          {"cache", cache_json},
          {"per_thread", per_thread}};
}

nlohmann::json StatsJson(const RenderArgs& a, const render::Camera& camera, int b, int threads,
                         const render::IsoRenderStats& s, const render::PagedVolume& volume,
                         const std::vector<double>& frame_seconds) {
  nlohmann::json j = FrameStatsJson(a, camera, b, threads, s, "intersections", &render::RenderThreadWork::intersections,
                                    volume, frame_seconds);
  j.update({{"mode", "iso"}, {"iso", a.iso}, {"intersections", s.intersections}, {"composition_steps", 0}});
  return j;
}

nlohmann::json DvrStatsJson(const RenderArgs& a, const render::Camera& camera, int b, int threads,
                            const render::DvrRenderStats& s, const render::PagedVolume& volume,
                            const std::vector<double>& frame_seconds) {
  nlohmann::json j = FrameStatsJson(a, camera, b, threads, s, "composition_steps",
                                    &render::DvrThreadWork::composition_steps, volume, frame_seconds);
  j.update({{"mode", "dvr"},
            {"tf", a.tf},
            {"step", a.step},
            {"ert", a.ert},
            {"epsilon", a.epsilon},
            {"preintegrate", a.preintegrate},
            {"shading", a.shading},
            {"early_terminated", s.early_terminated},
            {"composition_steps", s.composition_steps},
            {"composition_steps_beyond_k", s.composition_steps_beyond_k},
            {"esl_efficiency", s.EslEfficiency()}});
  return j;
}

// "render MODE WxH, k=K, blocks of B^3, T thread(s)" (the caller ends the line).
void PrintHeader(const nlohmann::json& j, std::ostream& out) {
  out << "render " << j["mode"].get<std::string>() << " " << j["width"] << "x" << j["height"] << ", k=" << j["k"]
      << ", blocks of " << j["block_size"] << "^3, " << j["threads"] << " thread(s)";
}

void PrintTimes(const nlohmann::json& j, std::ostream& out) {
  out << "  phase I " << FormatSeconds(j["seconds"]["phase1"]) << ", phase II " << FormatSeconds(j["seconds"]["phase2"])
      << ", total " << FormatSeconds(j["seconds"]["total"]) << "\n";
}

// The cache line, then a line per thread: its rays, `counters` (the mode's own), its phase times.
void PrintCacheAndThreads(const nlohmann::json& j, std::ostream& out,
                          const std::function<void(const nlohmann::json& w, std::ostream& out)>& counters) {
  out << "  cache: " << j["cache"]["misses"] << " misses, " << j["cache"]["hits"] << " hits, "
      << j["cache"]["prefetched"] << " prefetched, " << FormatBytes(j["cache"]["bytes_read"]) << " read\n";
  for (size_t t = 0; t < j["per_thread"].size(); ++t) {
    const auto& w = j["per_thread"][t];
    out << "  thread " << t << ": rays " << w["rays"];
    counters(w, out);
    out << ", phase I " << FormatSeconds(w["phase1_seconds"]) << ", phase II " << FormatSeconds(w["phase2_seconds"])
        << "\n";
  }
}

void PrintStats(const nlohmann::json& j, std::ostream& out) {
  PrintHeader(j, out);
  out << "\n";
  PrintTimes(j, out);
  out << "  rays " << j["rays"] << " (" << j["rays_without_hit"] << " without hit, " << j["resumed_rays"]
      << " resumed after a full list), traversal steps " << j["traversal_steps"] << ", intersections "
      << j["intersections"] << ", lists full " << j["lists_full"] << "\n";
  PrintCacheAndThreads(j, out, [](const nlohmann::json& w, std::ostream& o) {
    o << ", traversal " << w["traversal_steps"] << ", intersections " << w["intersections"];
  });
}

void PrintDvrStats(const nlohmann::json& j, std::ostream& out) {
  PrintHeader(j, out);
  out << ", step " << j["step"] << ", ert " << j["ert"] << "\n";
  PrintTimes(j, out);
  out << "  rays " << j["rays"] << " (" << j["rays_without_hit"] << " without contribution, " << j["resumed_rays"]
      << " resumed after a full list, " << j["early_terminated"] << " terminated early)\n"
      << "  composition steps " << j["composition_steps"] << " (" << j["composition_steps_beyond_k"]
      << " beyond the lists), traversal steps " << j["traversal_steps"] << ", ESL efficiency "
      << FormatFixed(100.0 * j["esl_efficiency"].get<double>(), 1) << "%, lists full " << j["lists_full"] << "\n";
  PrintCacheAndThreads(j, out, [](const nlohmann::json& w, std::ostream& o) {
    o << ", composition " << w["composition_steps"] << ", traversal " << w["traversal_steps"];
  });
}

// Writes the image, then the statistics as --json / --stats ask; returns the exit status.
int WriteAndReport(const RenderArgs& a, const render::Image& image, const std::function<nlohmann::json()>& stats_json,
                   void (*print)(const nlohmann::json&, std::ostream&), CommandContext& ctx) {
  Status written = render::WriteImage(ctx.fs, a.out, image);
  if (!written.ok()) return ReportError("render", written, ctx);
  const nlohmann::json j = stats_json();
  if (a.json) ctx.out << j.dump() << "\n";
  if (a.stats && !a.json) print(j, ctx.out);
  return 0;
}

// Renders `repeat` frames of one volume (its block cache stays warm after the first); returns the
// last frame's result and every frame's seconds.
template <typename FrameResult, typename Render>
Result<std::pair<FrameResult, std::vector<double>>> RenderFrames(int repeat, const Render& render) {
  std::vector<double> seconds;
  for (int r = 0;; ++r) {
    auto result = render();
    if (!result.ok()) return result.status();
    seconds.push_back(result->stats.total_seconds);
    if (r + 1 >= repeat) return std::make_pair(std::move(result).value(), std::move(seconds));
  }
}

// --tf FILE or --tf preset:NAME.
Result<render::TransferFunction> LoadTransferFunction(const std::string& tf, CommandContext& ctx) {
  if (tf.empty()) return Status::InvalidArgument("--tf: required with --mode dvr (a JSON file or preset:NAME)");
  constexpr std::string_view kPreset = "preset:";
  if (tf.rfind(kPreset, 0) == 0) return render::PresetTransferFunction(std::string_view(tf).substr(kPreset.size()));
  VOXSTORE_ASSIGN_OR_RETURN(std::string text, ReadFileToString(ctx.fs, tf));
  return render::ParseTransferFunctionJson(text, tf);
}

// Renders with --mode dvr and reports; returns the exit status.
int RenderDvr(RenderArgs& a, const render::Camera& camera, int b, size_t budget, render::PagedVolume* volume,
              CommandContext& ctx) {
  auto fail = [&](const Status& s) { return ReportError("render", s, ctx); };
  auto tf = LoadTransferFunction(a.tf, ctx);
  if (!tf.ok()) return fail(tf.status());
  const int threads = ResolveThreads(a.threads);
  std::unique_ptr<render::PagedVolume> gradient;
  if (tf->uses_gradient()) {
    auto opened = render::OpenGradientVolume(volume, budget, threads);
    if (!opened.ok()) return fail(opened.status());
    gradient = std::move(opened).value();
  }
  render::DvrRenderOptions options;
  options.step = a.step;
  options.ert = a.ert;
  options.epsilon = a.epsilon;
  options.k = a.k;
  options.threads = threads;
  options.preintegrate = a.preintegrate;
  options.shading = a.shading;
  auto result = RenderFrames<render::DvrRenderResult>(a.repeat, [&] {
    return render::RenderVolumeDvr({volume, gradient.get()}, camera, *tf, options);
  });
  if (!result.ok()) return fail(result.status());
  return WriteAndReport(
      a, result->first.image,
      [&] { return DvrStatsJson(a, camera, b, threads, result->first.stats, *volume, result->second); }, PrintDvrStats,
      ctx);
}

}  // namespace

int RunRender(const std::vector<std::string>& args, CommandContext& ctx) {
  po::options_description options("render options");
  RenderArgs a;
  options.add_options()
      ("store", po::value(&a.store), "store directory (with --timestep)")
      ("timestep", po::value(&a.timestep), "time step to render")
      ("mode", po::value(&a.mode)->default_value("iso"), "iso (isosurface ray casting) | dvr (direct volume rendering)")
      ("iso", po::value(&a.iso), "iso: isovalue λ, the surface where the field crosses it (required)")
      ("tf", po::value(&a.tf), "dvr: transfer function JSON file, or preset:ct-bone|ct-skin|rmi (required)")
      ("step", po::value(&a.step)->default_value(0.5), "dvr: sample distance Δt (voxels)")
      ("ert", po::value(&a.ert)->default_value(0.99, "0.99"), "dvr: early ray termination opacity (1 = off)")
      ("epsilon", po::value(&a.epsilon)->default_value(0), "dvr: opacity ε under which blocks count as transparent")
      ("preintegrate", po::bool_switch(&a.preintegrate), "dvr: pre-integrated 1D transfer function")
      ("shading", po::bool_switch(&a.shading), "dvr: gradient (headlight) shading")
      ("camera", po::value(&a.camera), "camera JSON file (DESIGN.md)")
      ("view", po::value(&a.view), "far | close: the views of §5.6 (with --phi, --theta)")
      ("phi", po::value(&a.phi)->default_value(45), "zenith angle of the eye, degrees")
      ("theta", po::value(&a.theta)->default_value(22.5), "azimuth angle of the eye, degrees")
      ("size", po::value(&a.size), "image size WxH (default: the camera's, 512x512 for --view)")
      ("out", po::value(&a.out)->required(), "output image: .png (8-bit RGBA) or .exr (RGBA + Z)")
      ("k", po::value(&a.k), "block list bound per 2x2 pixels (default 22 iso, 55 dvr); 0 = octree ray caster")
      ("block", po::value(&a.block)->default_value("auto"), "block size: auto (iso: by view, dvr: 8) | 4 | 8")
      ("threads", po::value(&a.threads)->default_value(0), "threads (0 = all cores)")
      ("cache-budget", po::value(&a.cache_budget)->default_value("1G"), "block cache budget, e.g. 512M")
      ("repeat", po::value(&a.repeat)->default_value(1), "render the frame N times (warm cache after the first); "
                                                          "the statistics are the last frame's")
      ("stats", po::bool_switch(&a.stats), "print the renderer's statistics")
      ("json", po::bool_switch(&a.json), "print the statistics as one JSON object");
  AddSourceOptions(&options, &a.source);
  po::variables_map vm;
  bool help = false;
  if (!ParseCommandLine("render", options, args, ctx, &vm, &help)) return 2;
  if (help) return 0;
  auto fail = [&](const Status& s) { return ReportError("render", s, ctx); };

  if (a.mode != "iso" && a.mode != "dvr") return fail(Status::Unsupported("--mode " + a.mode + ": expected iso or dvr"));
  const bool dvr = a.mode == "dvr";
  if (!vm.count("k")) a.k = dvr ? 55 : 22;
  if (!dvr && !vm.count("iso")) return fail(Status::InvalidArgument("--iso: required with --mode iso"));
  if (a.k < 0) return fail(Status::InvalidArgument("--k " + std::to_string(a.k) + ": expected >= 0"));
  if (a.threads < 0) return fail(Status::InvalidArgument("--threads: expected >= 0"));
  if (a.repeat < 1) return fail(Status::InvalidArgument("--repeat " + std::to_string(a.repeat) + ": expected >= 1"));
  if (a.store.empty() && a.source.input.empty()) return fail(Status::InvalidArgument("--store or --input: required"));
  if (Status s = render::CheckImagePath(a.out); !s.ok()) return fail(s);
  auto budget = ParseByteSize("--cache-budget", a.cache_budget);
  if (!budget.ok()) return fail(budget.status());
  auto origin = OpenOrigin(a, ctx);
  if (!origin.ok()) return fail(origin.status());
  const VolumeInfo& info = origin->info;
  if (!dvr) {
    if (Status s = CheckIsoValue(a.iso, info.type); !s.ok()) return fail(s);
  }
  auto camera = MakeCamera(a, info.dims, ctx);
  if (!camera.ok()) return fail(camera.status());
  int b = 0;
  if (a.block == "auto") {
    b = dvr ? render::kDvrBlockSize : render::ChooseBlockSize(*camera, info.dims);
  } else if (a.block == "4" || a.block == "8") {
    b = a.block[0] - '0';
  } else {
    return fail(Status::InvalidArgument("--block " + a.block + ": expected auto, 4 or 8"));
  }
  if (origin->input) {
    TerminalProgress progress(ctx.out, ctx.interactive, "blocks");
    const int sizes[] = {b};
    Status built = render::BuildBlockDirectory(origin->fs, origin->dir, origin->input.get(), sizes, &progress);
    progress.Finish();
    if (!built.ok()) return fail(built);
  }
  auto opened = origin->input ? render::OpenPagedVolume(origin->fs, origin->dir, b, *budget)
                              : render::OpenStepPagedVolume(*origin->step, b, *budget);
  if (!opened.ok()) return fail(opened.status());
  render::PagedVolume& volume = **opened;
  if (dvr) return RenderDvr(a, *camera, b, *budget, &volume, ctx);
  const int threads = ResolveThreads(a.threads);
  auto result = RenderFrames<render::IsoRenderResult>(
      a.repeat, [&] { return render::RenderIsosurface(&volume, *camera, {a.iso, a.k, threads, true}); });
  if (!result.ok()) return fail(result.status());
  return WriteAndReport(
      a, result->first.image,
      [&] { return StatsJson(a, *camera, b, threads, result->first.stats, volume, result->second); }, PrintStats, ctx);
}

}  // namespace voxstore::tools
