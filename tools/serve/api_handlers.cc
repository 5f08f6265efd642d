#include "tools/serve/api_handlers.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <cmath>
#include <nlohmann/json.hpp>
#include <thread>

#include "tools/info_json.h"
#include "tools/serve/image_encoding.h"
#include "tools/serve/render_request.h"
#include "voxstore/query.h"

namespace voxstore::tools::serve {

unsigned HttpStatusOf(const Status& status) {
  switch (status.code()) {
    case Status::Code::kNotFound: return 404;
    case Status::Code::kInvalidArgument:
    case Status::Code::kUnsupported: return 400;
    case Status::Code::kCancelled: return 409;
    default: return 500;
  }
}

namespace {

using Clock = std::chrono::steady_clock;

ApiResponse ErrorOf(const Status& status) { return JsonError(HttpStatusOf(status), status.message()); }

// "7" → 7; one line otherwise.
Result<int64_t> ParseInteger(const std::string& what, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno != 0 || v < 0) {
    return Status::InvalidArgument(what + " '" + text.substr(0, 40) + "': expected a non-negative integer");
  }
  return static_cast<int64_t>(v);
}

Result<double> ParseNumber(const std::string& what, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v)) {
    return Status::InvalidArgument(what + " '" + text.substr(0, 40) + "': expected a finite number");
  }
  return v;
}

ApiResponse ListStores(const ServeState& state) {
  nlohmann::json stores = nlohmann::json::array();
  for (const ServedStore& s : state.stores()) {
    auto d = s.store->Describe();
    auto steps = s.store->Timesteps();
    if (!d.ok()) return ErrorOf(d.status());
    if (!steps.ok()) return ErrorOf(steps.status());
    stores.push_back({{"name", s.name},
                      {"dims", {d->volume.dims.x, d->volume.dims.y, d->volume.dims.z}},
                      {"type", ScalarTypeName(d->volume.type)},
                      {"timesteps", *steps}});
  }
  return JsonResponse(nlohmann::json{{"stores", stores},
                                     {"presets", TransferFunction::PresetNames()},
                                     {"max_image_side", state.options().max_image_side},
                                     {"jpeg", HaveJpeg()}}
                          .dump());
}

ApiResponse Stats(ServeState& state) {
  const RenderPool::Stats pool = state.pool().stats();
  return JsonResponse(nlohmann::json{{"frames", pool.frames},
                                     {"superseded", pool.superseded_waiting + pool.superseded_running},
                                     {"superseded_waiting", pool.superseded_waiting},
                                     {"superseded_running", pool.superseded_running},
                                     {"dropped_unsent", state.dropped_frames.load()},
                                     {"renderers", state.renderers().size()},
                                     {"renderer_capacity", state.renderers().capacity()},
                                     {"renderer_evictions", state.renderers().evictions()},
                                     {"requests", state.requests.load()},
                                     {"connections", state.connections.load()},
                                     {"refused_connections", state.refused_connections.load()},
                                     {"errors", state.errors.load()}}
                          .dump());
}

ApiResponse Describe(const ServedStore& s, int64_t t) {
  auto info = s.store->Info(t);
  if (!info.ok()) return ErrorOf(info.status());
  nlohmann::json j = StoreInfoJson(*info);
  for (const StepInfo& step : info->steps) j["timesteps"].push_back(StepInfoJson(step, info->partition_paths.size() > 1));
  j["name"] = s.name;
  return JsonResponse(j.dump());
}

ApiResponse Histogram(const ServedStore& s, int64_t t) {
  auto step = s.store->OpenStep(t);
  if (!step.ok()) return ErrorOf(step.status());
  auto h = (*step)->Histogram();
  if (!h.ok()) return ErrorOf(h.status());
  return JsonResponse(HistogramJson(*h).dump());
}

// One sample of `type` at `p` as double.
double SampleAt(const uint8_t* p, ScalarType type) {
  switch (type) {
    case ScalarType::kUint8: return *p;
    case ScalarType::kUint16: { uint16_t v; std::memcpy(&v, p, 2); return v; }
    case ScalarType::kInt16: { int16_t v; std::memcpy(&v, p, 2); return v; }
    case ScalarType::kFloat32: { float v; std::memcpy(&v, p, 4); return v; }
  }
  return 0;
}

// An axis-aligned slice read back exactly (Step::ReadBox) as a grey PNG: (v − lo) / (hi − lo),
// lo and hi the step's range unless given. x and y slices have z upwards; z slices y downwards.
ApiResponse Slice(const ServedStore& s, int64_t t, const Target& target, const ServeOptions& options) {
  auto get = [&](const char* key) -> const std::string* {
    auto it = target.query.find(key);
    return it == target.query.end() ? nullptr : &it->second;
  };
  const std::string axis = get("axis") ? *get("axis") : "z";
  const int a = axis == "x" ? 0 : axis == "y" ? 1 : axis == "z" ? 2 : -1;
  if (a < 0) return JsonError(400, "axis '" + axis.substr(0, 20) + "': expected x, y or z");
  auto step = s.store->OpenStep(t);
  if (!step.ok()) return ErrorOf(step.status());
  const Dims dims = (*step)->info().dims;
  const std::array<int64_t, 3> n = {dims.x, dims.y, dims.z};
  int64_t index = n[a] / 2;
  if (get("index")) {
    auto parsed = ParseInteger("index", *get("index"));
    if (!parsed.ok()) return ErrorOf(parsed.status());
    index = *parsed;
  }
  if (index >= n[a]) return JsonError(400, "index " + std::to_string(index) + ": expected 0.." + std::to_string(n[a] - 1));
  VoxelBox box{{0, 0, 0}, n};
  box.lo[a] = index;
  box.hi[a] = index + 1;
  const int64_t width = a == 0 ? n[1] : n[0], height = a == 2 ? n[1] : n[2];
  if (width > options.max_slice_side || height > options.max_slice_side) return JsonError(400, "slice larger than the server's bound");
  double lo = 0, hi = 0;
  if (!get("lo") || !get("hi")) {
    auto h = (*step)->Histogram();
    if (!h.ok()) return ErrorOf(h.status());
    lo = h->min;
    hi = h->max;
  }
  for (auto [key, value] : {std::pair{"lo", &lo}, std::pair{"hi", &hi}}) {
    if (!get(key)) continue;
    auto parsed = ParseNumber(key, *get(key));
    if (!parsed.ok()) return ErrorOf(parsed.status());
    *value = *parsed;
  }
  auto source = (*step)->ReadBox(box);
  if (!source.ok()) return ErrorOf(source.status());
  const VolumeInfo& info = (*source)->info();
  std::vector<uint8_t> samples(static_cast<size_t>(info.dims.Voxels()) * ScalarSize(info.type));
  if (Status st = (*source)->ReadSlices(0, info.dims.z, samples.data()); !st.ok()) return ErrorOf(st);
  Image image(static_cast<int>(width), static_cast<int>(height));
  const double scale = hi > lo ? 1.0 / (hi - lo) : 0.0;
  const size_t bytes = ScalarSize(info.type);
  for (int64_t j = 0; j < height; ++j) {
    for (int64_t i = 0; i < width; ++i) {
      // The box is x fastest, then y, then z; one of its axes has extent 1.
      const int64_t row = a == 2 ? j : height - 1 - j;
      const size_t at = static_cast<size_t>(row * width + i);
      const double v = std::clamp((SampleAt(&samples[at * bytes], info.type) - lo) * scale, 0.0, 1.0);
      float* px = &image.rgba[image.Index(static_cast<int>(i), static_cast<int>(j)) * 4];
      px[0] = px[1] = px[2] = static_cast<float>(v);
      px[3] = 1;
    }
  }
  auto png = EncodePng(image);
  if (!png.ok()) return ErrorOf(png.status());
  ApiResponse r;
  r.content_type = "image/png";
  r.body = std::move(*png);
  return r;
}

// The PLY of (t, λ) as `voxstore query --out` writes it, spooled to a file and streamed from there
// (a mesh may exceed memory); on a thread of its own, at most options.max_queries at once.
void Query(const ServedStore& s, int64_t t, const Target& target, ServeState& state, const Reply& reply) {
  auto iso_text = target.query.find("iso");
  if (iso_text == target.query.end()) return reply(JsonError(400, "iso: required (?iso=VALUE)"));
  auto iso = ParseNumber("iso", iso_text->second);
  if (!iso.ok()) return reply(ErrorOf(iso.status()));
  const bool normals = target.query.count("normals") && target.query.at("normals") == "1";
  auto step = s.store->OpenStep(t);
  if (!step.ok()) return reply(ErrorOf(step.status()));
  if (Status v = ValidateIsovalue(*iso, (*step)->info().type); !v.ok()) return reply(ErrorOf(v));
  if (state.queries_running.fetch_add(1) >= state.options().max_queries) {
    --state.queries_running;
    return reply(JsonError(503, "too many meshes being extracted; try again"));
  }
  std::thread([&state, name = s.name, t, step = *step, iso = *iso, normals, reply = Reply(reply)]() mutable {
    {
      // Everything the query holds (the step's files, the connection, the names) is moved into this
      // scope and let go at its end, before the count: once it is 0, ~ServeState and whoever owns
      // the file system may go on.
      const std::shared_ptr<const Step> held_step = std::move(step);
      const Reply held_reply = std::move(reply);
      const std::string store_name = std::move(name);
      const std::string path = state.SpoolPath(".ply");
      Status st;
      {
        auto sink = OpenMeshFile(path, normals, DefaultFileSystem());  // unfinished, it removes its files
        st = sink.status();
        if (st.ok()) st = QueryIsosurface(*held_step, iso, {.normals = normals}, sink->get());
      }
      ApiResponse r = ErrorOf(st);
      if (st.ok()) {
        r = ApiResponse{.content_type = "application/octet-stream", .file = path};
        r.headers.emplace_back("Content-Disposition",
                               "attachment; filename=\"" + store_name + "_t" + std::to_string(t) + ".ply\"");
      }
      held_reply(std::move(r));
    }
    --state.queries_running;  // last: ~ServeState waits for it, and reply counts into state
  }).detach();
}

// A frame, rendered by the pool. Its statistics go in the X-Voxstore-Stats header: the renderer's
// (FrameStatsToJson) plus the time spent waiting and encoding.
void Render(const ApiRequest& request, const ServedStore& s, int64_t t, ServeState& state, const Reply& reply) {
  if (request.method != "POST") return reply(JsonError(405, "render: POST a JSON request"));
  const nlohmann::json body = nlohmann::json::parse(request.body, nullptr, false);
  if (body.is_discarded()) return reply(JsonError(400, "render: the body is not JSON"));
  auto renderer = state.renderers().Get(s.name, *s.store, t);
  if (!renderer.ok()) return reply(ErrorOf(renderer.status()));
  auto parsed = ParseRenderRequest(body, (*renderer)->info().dims, (*renderer)->info().type, state.options().max_image_side);
  if (!parsed.ok()) return reply(JsonError(400, parsed.status().message()));  // a bad request, whatever the code
  SubmitFrame(state, request.client, *renderer, std::move(*parsed), [reply](Result<RenderedFrame> frame) {
    if (!frame.ok()) return reply(ErrorOf(frame.status()));
    ApiResponse r;
    r.content_type = frame->image.content_type;
    r.body = std::move(frame->image.bytes);
    r.headers.emplace_back("X-Voxstore-Stats", frame->stats_json);
    reply(std::move(r));
  });
}

}  // namespace

void SubmitFrame(ServeState& state, uint64_t client, std::shared_ptr<Renderer> renderer, RenderRequest request,
                 std::function<void(Result<RenderedFrame>)> done) {
  const Clock::time_point submitted = Clock::now();
  auto shared_done = std::make_shared<std::function<void(Result<RenderedFrame>)>>(std::move(done));
  state.pool().Submit(client, {
      .run = [renderer, request = std::move(request), shared_done, submitted](Progress* progress) {
        const Clock::time_point started = Clock::now();
        auto frame = RenderRequested(*renderer, request, progress);
        if (!frame.ok()) {
          (*shared_done)(frame.status());
          return frame.status().code() != Status::Code::kCancelled;
        }
        const Clock::time_point rendered = Clock::now();
        auto image = EncodeImage(frame->image, request.format, request.quality);
        if (!image.ok()) {
          (*shared_done)(image.status());
          return true;
        }
        nlohmann::json stats = nlohmann::json::parse(FrameStatsToJson(frame->stats));
        stats["seconds"]["queue"] = std::chrono::duration<double>(started - submitted).count();
        stats["seconds"]["encode"] = std::chrono::duration<double>(Clock::now() - rendered).count();
        stats["format"] = image->content_type;
        (*shared_done)(RenderedFrame{std::move(*image), stats.dump()});
        return true;
      },
      .superseded = [shared_done] { (*shared_done)(Status::Cancelled("superseded by a newer request of this client")); },
  });
}

void HandleApi(const ApiRequest& request, const Target& target, ServeState& state, const Reply& reply) {
  const std::vector<std::string>& seg = target.segments;
  if (seg.size() == 2 && seg[1] == "stores") return reply(ListStores(state));
  if (seg.size() == 2 && seg[1] == "stats") return reply(Stats(state));
  if (seg.size() < 5 || seg[1] != "stores" || seg[3] != "steps") return reply(JsonError(404, "no such endpoint"));
  const ServedStore* store = state.Find(seg[2]);
  if (!store) return reply(JsonError(404, "no store named '" + seg[2].substr(0, 80) + "'"));
  auto t = ParseInteger("time step", seg[4]);
  if (!t.ok()) return reply(ErrorOf(t.status()));
  if (seg.size() == 5) return reply(Describe(*store, *t));
  if (seg.size() != 6) return reply(JsonError(404, "no such endpoint"));
  if (seg[5] == "render") return Render(request, *store, *t, state, reply);
  if (request.method != "GET") return reply(JsonError(405, "method " + request.method + ": expected GET"));
  if (seg[5] == "histogram") return reply(Histogram(*store, *t));
  if (seg[5] == "slice") return reply(Slice(*store, *t, target, state.options()));
  if (seg[5] == "query") return Query(*store, *t, target, state, reply);
  return reply(JsonError(404, "no such endpoint"));
}

}  // namespace voxstore::tools::serve
