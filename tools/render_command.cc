// voxstore render: isosurface ray casting (--mode iso) or direct volume rendering with a 1D/2D
// transfer function (--mode dvr) of a stored time step (or of an input volume) into a PNG or
// OpenEXR image, with the renderer's statistics on --stats / --json (DESIGN.md). A thin client of
// the public Renderer (voxstore/render.h).
#include <functional>
#include <nlohmann/json.hpp>
#include <ostream>
#include <utility>
#include <vector>

#include "tools/cli_values.h"
#include "tools/command.h"
#include "tools/format.h"
#include "tools/render_volume.h"
#include "tools/source_options.h"
#include "tools/terminal_progress.h"
#include "voxstore/render.h"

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

// The step to render: a store's, or --input ingested into a store in memory (`scratch` holds it).
Result<std::shared_ptr<const Step>> OpenRenderStep(const RenderArgs& a, CommandContext& ctx,
                                                   std::unique_ptr<FileSystem>* scratch) {
  if (!a.store.empty()) {
    if (!a.source.input.empty()) return Status::InvalidArgument("--store and --input: give one of them");
    if (a.timestep < 0) return Status::InvalidArgument("--timestep: required with --store");
    return OpenStoreStep(ctx.fs, a.store, a.timestep);
  }
  VOXSTORE_ASSIGN_OR_RETURN(SourceSpec spec, MakeSourceSpec(a.source));
  VOXSTORE_ASSIGN_OR_RETURN(std::unique_ptr<VolumeSource> input, OpenVolumeSource(ctx.fs, spec));
  *scratch = NewMemoryFileSystem();
  VOXSTORE_ASSIGN_OR_RETURN(std::unique_ptr<Store> store, Store::Create("input", scratch->get()));
  TerminalProgress progress(ctx.out, ctx.interactive, "ingest");
  VOXSTORE_RETURN_IF_ERROR(store->Ingest(0, input.get(), IngestOptions{}, &progress).status());
  progress.Finish();
  return store->OpenStep(0);
}

Result<Camera> MakeCamera(const RenderArgs& a, const Dims& dims, CommandContext& ctx) {
  if (a.camera.empty() == a.view.empty()) return Status::InvalidArgument("--camera or --view: give exactly one");
  Camera camera;
  if (!a.camera.empty()) {
    VOXSTORE_ASSIGN_OR_RETURN(std::string text, ReadFileToString(ctx.fs, a.camera));
    VOXSTORE_ASSIGN_OR_RETURN(camera, ParseCameraJson(text, a.camera));
  } else {
    VOXSTORE_ASSIGN_OR_RETURN(ViewKind kind, ParseViewKind(a.view));
    camera = MakeViewCamera(kind, a.phi, a.theta, dims, 512, 512);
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
  VOXSTORE_RETURN_IF_ERROR(ValidateCamera(camera, a.camera.empty() ? "camera" : a.camera));
  return camera;
}

// The library's statistics of the last frame, the cache counts summed over every frame, each
// frame's seconds, and the options of the mode that are not in them.
nlohmann::json StatsJson(const RenderArgs& a, const std::vector<Frame>& frames) {
  nlohmann::json j = nlohmann::json::parse(FrameStatsToJson(frames.back().stats));
  FrameStats::Cache cache;
  nlohmann::json seconds = nlohmann::json::array(), misses = nlohmann::json::array();
  for (const Frame& f : frames) {
    misses.push_back(f.stats.cache.misses);
    cache.hits += f.stats.cache.hits;
    cache.misses += f.stats.cache.misses;
    cache.prefetched += f.stats.cache.prefetched;
    cache.evictions += f.stats.cache.evictions;
    cache.bytes_read += f.stats.cache.bytes_read;
    seconds.push_back(f.stats.total_seconds);
  }
  j["cache"].update({{"hits", cache.hits},
                     {"misses", cache.misses},
                     {"prefetched", cache.prefetched},
                     {"evictions", cache.evictions},
                     {"bytes_read", cache.bytes_read}});
  if (j["cache"].contains("file_bytes_read")) {
    uint64_t file_bytes = 0;
    for (const Frame& f : frames) file_bytes += f.stats.cache.file_bytes_read.value_or(0);
    j["cache"]["file_bytes_read"] = file_bytes;
  }
  j["frame_seconds"] = seconds;
  j["frame_cache_misses"] = misses;  // per frame (a warm frame has none)
  if (a.mode == "dvr") {
    j.update({{"tf", a.tf},
              {"step", a.step},
              {"ert", a.ert},
              {"epsilon", a.epsilon},
              {"preintegrate", a.preintegrate},
              {"shading", a.shading}});
  } else {
    j["iso"] = a.iso;
  }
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

// Writes the last frame's image, then the statistics as --json / --stats ask; returns the exit status.
int WriteAndReport(const RenderArgs& a, const std::vector<Frame>& frames, CommandContext& ctx) {
  Status written = WriteImage(ctx.fs, a.out, frames.back().image);
  if (!written.ok()) return ReportError("render", written, ctx);
  const nlohmann::json j = StatsJson(a, frames);
  if (a.json) ctx.out << j.dump() << "\n";
  if (a.stats && !a.json) (a.mode == "dvr" ? PrintDvrStats : PrintStats)(j, ctx.out);
  return 0;
}

// --tf FILE or --tf preset:NAME (for samples of `type`).
Result<TransferFunction> LoadTransferFunction(const std::string& tf, ScalarType type, CommandContext& ctx) {
  if (tf.empty()) return Status::InvalidArgument("--tf: required with --mode dvr (a JSON file or preset:NAME)");
  constexpr std::string_view kPreset = "preset:";
  if (tf.rfind(kPreset, 0) == 0) return TransferFunction::Preset(std::string_view(tf).substr(kPreset.size()), type);
  VOXSTORE_ASSIGN_OR_RETURN(std::string text, ReadFileToString(ctx.fs, tf));
  return TransferFunction::FromJson(text, tf);
}

// Renders `a.repeat` frames with one Renderer (its caches stay warm after the first).
Result<std::vector<Frame>> RenderFrames(const RenderArgs& a, const std::function<Result<Frame>()>& render) {
  std::vector<Frame> frames;
  for (int r = 0; r < a.repeat; ++r) {
    VOXSTORE_ASSIGN_OR_RETURN(Frame frame, render());
    frames.push_back(std::move(frame));
  }
  return frames;
}

// The frames of --mode iso or dvr.
Result<std::vector<Frame>> RenderRequested(const RenderArgs& a, Renderer& renderer, const Camera& camera, int block,
                                           CommandContext& ctx) {
  if (a.mode == "dvr") {
    VOXSTORE_ASSIGN_OR_RETURN(TransferFunction tf, LoadTransferFunction(a.tf, renderer.info().type, ctx));
    const DvrOptions options{a.step, a.ert, a.epsilon, a.k, block, a.preintegrate, a.shading, a.threads};
    return RenderFrames(a, [&] { return renderer.RenderDvr(camera, tf, options); });
  }
  const IsosurfaceOptions options{a.iso, a.k, block, a.threads};
  return RenderFrames(a, [&] { return renderer.RenderIsosurface(camera, options); });
}

Result<int> ParseBlockSize(const std::string& block) {
  if (block == "auto") return 0;
  if (block == "4" || block == "8") return block[0] - '0';
  return Status::InvalidArgument("--block " + block + ": expected auto, 4 or 8");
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
      ("cache-budget", po::value(&a.cache_budget)->default_value("1G"), "memory for the blocks in use, the threads' block memos and the caches (values and gradients together), e.g. 512M")
      ("repeat", po::value(&a.repeat)->default_value(1), "render the frame N times (warm cache after the first); "
                                                          "the statistics are the last frame's, the cache counts summed over the frames")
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
  if (Status s = CheckImagePath(a.out); !s.ok()) return fail(s);
  auto budget = ParseByteSize("--cache-budget", a.cache_budget);
  if (!budget.ok()) return fail(budget.status());
  auto block = ParseBlockSize(a.block);
  if (!block.ok()) return fail(block.status());
  std::unique_ptr<FileSystem> scratch;
  auto step = OpenRenderStep(a, ctx, &scratch);
  if (!step.ok()) return fail(step.status());
  const VolumeInfo& info = (*step)->info();
  if (!dvr) {
    if (Status s = ValidateIsovalue(a.iso, info.type); !s.ok()) return fail(s);
  }
  auto camera = MakeCamera(a, info.dims, ctx);
  if (!camera.ok()) return fail(camera.status());
  auto renderer = Renderer::Open(*step, {.memory_budget = *budget});
  if (!renderer.ok()) return fail(renderer.status());
  auto frames = RenderRequested(a, **renderer, *camera, *block, ctx);
  if (!frames.ok()) return fail(frames.status());
  return WriteAndReport(a, *frames, ctx);
}

}  // namespace voxstore::tools
