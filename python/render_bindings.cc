// voxstore.Renderer and voxstore.Frame: isosurface and DVR images of a stored time step as numpy
// arrays, through the library's Renderer (voxstore/render.h), which keeps its block caches warm
// across the frames of one Renderer. Store.render() is a one-frame Renderer.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "python/bindings.h"
#include "python/call_in_background.h"
#include "python/errors.h"
#include "python/py_store.h"
#include "voxstore/camera.h"
#include "voxstore/image.h"
#include "voxstore/render.h"

namespace py = pybind11;

namespace voxstore::python {
namespace {

struct PyFrame {
  py::array rgba;         // H × W × 4 uint8 (the PNG's bytes)
  py::array rgba_linear;  // H × W × 4 float32, linear in [0, 1]
  py::array depth;        // H × W float32, inf where nothing was hit
  py::dict stats;         // the keys of `voxstore render --json`
  std::shared_ptr<const Image> image;
};

// An H × W × channels view of `values`, owned by `owner`.
template <typename T>
py::array ImageView(const std::vector<T>& values, int width, int height, int channels, const py::capsule& owner) {
  const py::ssize_t c = channels, w = width, h = height, s = sizeof(T);
  if (channels == 1) return py::array_t<T>({h, w}, {w * s, s}, values.data(), owner);
  return py::array_t<T>({h, w, c}, {w * c * s, c * s, s}, values.data(), owner);
}

PyFrame WrapFrame(Frame frame) {
  struct Owned {
    std::shared_ptr<const Image> image;
    std::vector<uint8_t> rgba8;
  };
  auto* owned = new Owned{std::make_shared<const Image>(std::move(frame.image)), {}};
  owned->rgba8 = ImageToRgba8(*owned->image);
  py::capsule owner(owned, [](void* p) { delete static_cast<Owned*>(p); });
  const Image& image = *owned->image;
  PyFrame out;
  out.rgba = ImageView(owned->rgba8, image.width, image.height, 4, owner);
  out.rgba_linear = ImageView(image.rgba, image.width, image.height, 4, owner);
  out.depth = ImageView(image.depth, image.width, image.height, 1, owner);
  out.stats = py::module_::import("json").attr("loads")(FrameStatsToJson(frame.stats));
  out.image = owned->image;
  return out;
}

// tf: a dict (the JSON object), "preset:NAME" (for samples of `type`), or the path of a JSON file.
TransferFunction ToTransferFunction(const py::object& tf, ScalarType type) {
  if (py::isinstance<py::dict>(tf)) {
    const std::string json = py::str(py::module_::import("json").attr("dumps")(tf));
    return ValueOrThrow(TransferFunction::FromJson(json, "tf"));
  }
  if (!py::isinstance<py::str>(tf)) ThrowStatus(Status::InvalidArgument("tf: expected a dict, 'preset:NAME' or a path"));
  const std::string text = py::str(tf);
  constexpr std::string_view kPreset = "preset:";
  if (text.rfind(kPreset, 0) == 0) return ValueOrThrow(TransferFunction::Preset(std::string_view(text).substr(kPreset.size()), type));
  const std::string json = ValueOrThrow(ReadFileToString(DefaultFileSystem(), text));
  return ValueOrThrow(TransferFunction::FromJson(json, text));
}

// camera: a dict of DESIGN.md's camera JSON, or None for the view (far/close) from phi and theta;
// size (w, h) overrides the camera's.
Camera ToCamera(const py::object& camera, const std::string& view, double phi, double theta,
                const std::optional<std::pair<int, int>>& size, const Dims& dims) {
  if (size && (size->first < 1 || size->second < 1)) {
    ThrowStatus(Status::InvalidArgument("size (" + std::to_string(size->first) + ", " + std::to_string(size->second) +
                                        "): expected a positive width and height"));
  }
  Camera c;
  if (!camera.is_none()) {
    if (!py::isinstance<py::dict>(camera)) ThrowStatus(Status::InvalidArgument("camera: expected a dict or None"));
    const std::string json = py::str(py::module_::import("json").attr("dumps")(camera));
    c = ValueOrThrow(ParseCameraJson(json, "camera"));
  } else {
    const auto [w, h] = size.value_or(std::pair{512, 512});
    c = MakeViewCamera(ValueOrThrow(ParseViewKind(view)), phi, theta, dims, w, h);
  }
  if (size) std::tie(c.width, c.height) = *size;
  ThrowIfError(ValidateCamera(c, "camera"));
  return c;
}

// One Python Renderer: the library's Renderer of one step (its frames are serialised by it).
class PyRenderer {
 public:
  PyRenderer(const PyStore& store, int64_t timestep, uint64_t memory_budget) {
    const std::shared_ptr<Store> opened = store.Get();
    Result<std::shared_ptr<const Step>> step = Status::Unsupported("not opened");
    {
      py::gil_scoped_release release;
      step = opened->OpenStep(timestep);
    }
    renderer_ = ValueOrThrow(Renderer::Open(ValueOrThrow(std::move(step)), {.memory_budget = memory_budget}));
  }

  PyFrame Render(const std::string& mode, std::optional<double> iso, const py::object& tf, const py::object& camera,
                 const std::string& view, double phi, double theta, std::optional<std::pair<int, int>> size,
                 std::optional<int> k, int block, int threads, double step, double ert, double epsilon,
                 bool preintegrate, bool shading) {
    if (mode != "iso" && mode != "dvr") ThrowStatus(Status::InvalidArgument("mode '" + mode + "': expected 'iso' or 'dvr'"));
    const Camera c = ToCamera(camera, view, phi, theta, size, renderer_->info().dims);
    std::atomic<bool> cancel{false};
    FlagProgress progress(cancel);
    std::optional<Result<Frame>> frame;
    if (mode == "iso") {
      if (!iso) ThrowStatus(Status::InvalidArgument("iso: required with mode='iso'"));
      const IsosurfaceOptions options{*iso, k.value_or(22), block, threads};
      ThrowIfError(CallInBackground(
          [&] {
            frame = renderer_->RenderIsosurface(c, options, &progress);
            return frame->status();
          },
          cancel));
    } else {
      if (tf.is_none()) ThrowStatus(Status::InvalidArgument("tf: required with mode='dvr'"));
      const TransferFunction function = ToTransferFunction(tf, renderer_->info().type);
      const DvrOptions options{step, ert, epsilon, k.value_or(55), block, preintegrate, shading, threads};
      ThrowIfError(CallInBackground(
          [&] {
            frame = renderer_->RenderDvr(c, function, options, &progress);
            return frame->status();
          },
          cancel));
    }
    return WrapFrame(std::move(**frame));
  }

 private:
  std::unique_ptr<Renderer> renderer_;
};

constexpr char kRenderDoc[] =
    "Renders the step: mode 'iso' (isovalue iso) or 'dvr' (transfer function tf: a dict of the JSON format, "
    "'preset:NAME' or a JSON file's path). The camera is a dict {eye, center, up, fovy_deg, width, height} "
    "(voxel space) or, when None, the view 'far' or 'close' from zenith phi and azimuth theta (degrees); size "
    "(w, h) sets the image size. k: block list bound (default 22 iso, 55 dvr; 0 = the octree caster); block: "
    "0 (auto), 4 or 8; threads: 0 = all cores; step, ert, epsilon, preintegrate, shading: DVR's options as "
    "`voxstore render`. Returns a Frame. Releases the GIL; Ctrl-C stops it.";

// Registers Renderer.render's keyword arguments on `def` (a py::class_ or a function).
template <typename Def>
auto WithRenderArgs(Def&& def) {
  return std::forward<Def>(def)(py::kw_only(), py::arg("mode") = "iso", py::arg("iso") = py::none(),
                                py::arg("tf") = py::none(), py::arg("camera") = py::none(), py::arg("view") = "far",
                                py::arg("phi") = 45.0, py::arg("theta") = 22.5, py::arg("size") = py::none(),
                                py::arg("k") = py::none(), py::arg("block") = 0, py::arg("threads") = 0,
                                py::arg("step") = 0.5, py::arg("ert") = 0.99, py::arg("epsilon") = 0.0,
                                py::arg("preintegrate") = false, py::arg("shading") = false);
}

}  // namespace

void BindRender(py::module_& m) {
  py::class_<PyFrame>(m, "Frame", "A rendered image: rgba, rgba_linear, depth (numpy views) and stats.")
      .def_readonly("rgba", &PyFrame::rgba, "H x W x 4 uint8, row 0 at the top (the PNG's pixels)")
      .def_readonly("rgba_linear", &PyFrame::rgba_linear, "H x W x 4 float32 linear colour and opacity in [0, 1]")
      .def_readonly("depth", &PyFrame::depth, "H x W float32 distance from the eye to the hit, inf where none")
      .def_readonly("stats", &PyFrame::stats, "The frame's figures: the keys of `voxstore render --json`")
      .def(
          "save",
          [](const PyFrame& frame, const py::object& path) {
            ThrowIfError(WriteImage(DefaultFileSystem(), py::str(path), *frame.image));
          },
          py::arg("path"), "Writes .png (8-bit RGBA) or .exr (half RGBA + float Z), as `voxstore render --out`.");

  auto renderer = py::class_<PyRenderer>(
      m, "Renderer",
      "Renders one time step of a Store, frame after frame, keeping the blocks it read cached (within "
      "memory_budget bytes) so that later frames read only what a new view adds.");
  renderer.def(py::init<const PyStore&, int64_t, uint64_t>(), py::arg("store"), py::arg("timestep"), py::kw_only(),
               py::arg("memory_budget") = uint64_t{1} << 30);
  WithRenderArgs([&](auto&&... args) { return renderer.def("render", &PyRenderer::Render, args..., kRenderDoc); });

  static const std::string kStoreRenderDoc =
      "One frame of a time step (a Renderer of its own; use voxstore.Renderer for many frames). " +
      std::string(kRenderDoc);
  py::object store = m.attr("Store");
  WithRenderArgs([&](auto&&... args) {
    return py::setattr(
        store, "render",
        py::cpp_function(
            [](const PyStore& self, int64_t timestep, const std::string& mode, std::optional<double> iso,
               const py::object& tf, const py::object& camera, const std::string& view, double phi, double theta,
               std::optional<std::pair<int, int>> size, std::optional<int> k, int block, int threads, double step,
               double ert, double epsilon, bool preintegrate, bool shading) {
              PyRenderer r(self, timestep, uint64_t{1} << 30);
              return r.Render(mode, iso, tf, camera, view, phi, theta, size, k, block, threads, step, ert, epsilon,
                              preintegrate, shading);
            },
            py::name("render"), py::is_method(store), py::sibling(py::getattr(store, "render", py::none())),
            py::arg("timestep"), args...,
            kStoreRenderDoc.c_str()));
  });
}

}  // namespace voxstore::python
