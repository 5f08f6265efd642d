// voxstore.synth: the procedural volumes of `voxstore synth` (voxstore/procedural_source.h) as a
// numpy array, computed with the GIL released, a slab at a time so that Ctrl-C stops it.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <atomic>
#include <string>
#include <vector>

#include "python/array_source.h"
#include "python/bindings.h"
#include "python/call_in_background.h"
#include "python/errors.h"
#include "voxstore/procedural_source.h"

namespace py = pybind11;

namespace voxstore::python {
namespace {

// Slices computed between two looks at the cancel flag.
constexpr int64_t kSlab = 16;

py::array Synth(const std::string& kind, const std::vector<int64_t>& dims, const py::object& dtype, uint64_t seed,
                int timestep, int total_timesteps, int threads) {
  if (dims.size() != 3) ThrowStatus(Status::InvalidArgument("synth: dims: expected (x, y, z)"));
  ProceduralSpec spec;
  spec.kind = kind;
  spec.dims = {dims[0], dims[1], dims[2]};
  spec.type = ValueOrThrow(ParseDtype(dtype));
  spec.seed = seed;
  spec.timestep = timestep;
  spec.timesteps = total_timesteps;
  spec.threads = threads;
  std::unique_ptr<VolumeSource> source = ValueOrThrow(MakeProceduralSource(spec));
  py::array out(DtypeOf(spec.type), std::vector<py::ssize_t>{spec.dims.z, spec.dims.y, spec.dims.x});
  auto* bytes = static_cast<char*>(out.mutable_data());
  const int64_t slice = source->info().SliceBytes();
  std::atomic<bool> cancel{false};
  ThrowIfError(CallInBackground(
      [&]() -> Status {
        for (int64_t z = 0; z < spec.dims.z; z += kSlab) {
          if (cancel) return Status::Cancelled("synth cancelled");
          const int64_t count = std::min(kSlab, spec.dims.z - z);
          VOXSTORE_RETURN_IF_ERROR(source->ReadSlices(z, count, bytes + z * slice));
        }
        return Status::Ok();
      },
      cancel));
  return out;
}

}  // namespace

void BindSynth(py::module_& m) {
  m.def("synth", &Synth, py::arg("kind"), py::arg("dims"), py::arg("dtype") = "uint8", py::kw_only(),
        py::arg("seed") = 1, py::arg("timestep") = 0, py::arg("total_timesteps") = 270, py::arg("threads") = 0,
        "A synthetic volume as `voxstore synth` makes it, as a C-contiguous numpy array indexed (z, y, x). kind: "
        "'rmi', 'sphere', 'marschner-lobb' or 'noise'; dims: (x, y, z), each at least 2; dtype: uint8, uint16, "
        "int16 or float32. The same arguments give the same bytes as the CLI's .raw file.");
  m.attr("synth_kinds") = ProceduralKinds();
}

}  // namespace voxstore::python
