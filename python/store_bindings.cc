// voxstore.Store: create/open a store, ingest numpy arrays or files, list, describe and verify its
// steps, and query isosurfaces (meshes and counts). Long calls run through CallInBackground.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <cmath>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "python/array_source.h"
#include "python/bindings.h"
#include "python/call_in_background.h"
#include "python/errors.h"
#include "python/mesh.h"
#include "python/py_store.h"
#include "voxstore/query.h"
#include "voxstore/store.h"
#include "voxstore/volume_source.h"

namespace py = pybind11;

namespace voxstore::python {
namespace {

// The dict of one step, with the keys of `voxstore info --json`.
py::dict StepDict(const StepInfo& step, bool partitioned) {
  const TimeStepStats& s = step.entry.stats;
  py::dict d;
  d["timestep"] = step.entry.timestep;
  d["directory"] = step.entry.directory;
  d["metacells"] = s.metacells;
  d["distinct_intervals"] = s.distinct_intervals;
  d["distinct_endpoints"] = s.distinct_endpoints;
  d["index_bytes"] = s.index_bytes;
  d["standard_index_bytes"] = s.standard_index_bytes;
  d["data_bytes"] = s.data_bytes;
  d["raw_bytes"] = s.raw_bytes;
  d["record_bytes"] = s.record_bytes;
  d["compression_ratio"] = s.data_bytes ? static_cast<double>(s.raw_bytes) / s.data_bytes : 1.0;
  for (const auto& [key, value] : s.extra) {
    // Counts and ingest tokens are integers, as info --json prints them.
    if (std::floor(value) == value && std::fabs(value) < 9007199254740992.0) {
      d[py::str(key)] = static_cast<int64_t>(value);
    } else {
      d[py::str(key)] = value;
    }
  }
  d["files"] = step.file_bytes;
  d["step_bytes"] = step.bytes;
  if (partitioned) d["partition_metacells"] = step.partition_metacells;
  return d;
}

// The dict of `voxstore info --json`.
py::dict InfoDict(const StoreInfo& info) {
  const StoreDescription& desc = info.description;
  const bool partitioned = info.partition_paths.size() > 1;
  py::dict d;
  d["dims"] = std::vector<int64_t>{desc.volume.dims.x, desc.volume.dims.y, desc.volume.dims.z};
  d["type"] = std::string(ScalarTypeName(desc.volume.type));
  d["spacing"] = std::vector<double>(desc.volume.spacing.begin(), desc.volume.spacing.end());
  d["metacell_size"] = desc.metacell_size;
  d["partitions"] = desc.partitions;
  d["compression"] = std::string(CompressionName(desc.compression));
  d["catalog_bytes"] = info.catalog_bytes;
  d["all_index_bytes"] = info.index_bytes;
  d["store_bytes"] = info.store_bytes;
  if (desc.volume.world) {
    py::dict world;
    world["voxel_to_world"] = std::vector<double>(desc.volume.world->voxel_to_world.begin(),
                                                  desc.volume.world->voxel_to_world.end());
    world["space"] = desc.volume.world->space;
    d["world"] = world;
  }
  if (desc.volume.rescale) {
    py::dict rescale;
    rescale["slope"] = desc.volume.rescale->slope;
    rescale["intercept"] = desc.volume.rescale->intercept;
    d["rescale"] = rescale;
  }
  if (partitioned) d["partition_dirs"] = info.partition_paths;
  py::list steps;
  for (const StepInfo& step : info.steps) steps.append(StepDict(step, partitioned));
  d["timesteps"] = steps;
  return d;
}

// The figures of one query, with the keys of `voxstore query --json`.
py::dict QueryStatsDict(int64_t timestep, double iso, const QueryStats& s) {
  py::dict d;
  d["timestep"] = timestep;
  d["iso"] = iso;
  d["active_metacells"] = s.active_metacells;
  d["active_cells"] = s.active_cells;
  d["triangles"] = s.triangles;
  d["vertices"] = s.vertices;
  d["bytes_read"] = s.bytes_read;
  d["active_bytes"] = s.active_bytes;
  d["requests"] = s.requests;
  d["ranges"] = s.ranges;
  d["triangles_per_second"] = s.total_seconds > 0 ? s.triangles / s.total_seconds : 0.0;
  d["read_mb_per_second"] = s.retrieval_seconds > 0 ? s.bytes_read / 1e6 / s.retrieval_seconds : 0.0;
  py::dict seconds;
  seconds["retrieval"] = s.retrieval_seconds;
  seconds["triangulation"] = s.triangulation_seconds;
  seconds["output"] = s.output_seconds;
  seconds["total"] = s.total_seconds;
  d["seconds"] = seconds;
  return d;
}

// "direct" (the CLI's default: no page cache), "mmap" or "buffered".
OpenStepOptions StepOptions(const std::string& io) {
  OpenStepOptions options;
  if (io == "direct") {
    options.brick_io.direct_io = true;
  } else if (io == "mmap") {
    options.brick_io.use_mmap = true;
  } else if (io != "buffered") {
    ThrowStatus(Status::InvalidArgument("io '" + io + "': expected direct, mmap or buffered"));
  }
  return options;
}

// The (t, λ) step opened with the GIL released, λ checked against its sample type.
std::shared_ptr<const Step> OpenForQuery(const PyStore& self, int64_t timestep, double iso, const std::string& io) {
  const std::shared_ptr<Store> store = self.Get();
  const OpenStepOptions options = StepOptions(io);
  Result<std::shared_ptr<const Step>> step = Status::Unsupported("not opened");
  {
    py::gil_scoped_release release;
    step = store->OpenStep(timestep, options);
  }
  std::shared_ptr<const Step> opened = ValueOrThrow(std::move(step));
  ThrowIfError(ValidateIsovalue(iso, opened->info().type));
  return opened;
}

// `value` as a double; TypeError naming `what` for anything but a number (a str included).
double Number(const py::handle& value, const char* what) {
  if (!PyNumber_Check(value.ptr()) || py::isinstance<py::str>(value)) {
    throw py::type_error(std::string(what) + ": expected numbers, not " +
                         std::string(py::str(value.get_type().attr("__name__"))));
  }
  return py::float_(py::reinterpret_borrow<py::object>(value));
}

// `values` as an iterable; TypeError naming `what` otherwise.
py::iterator Iterate(const py::handle& values, const char* what) {
  if (!py::hasattr(values, "__iter__") || py::isinstance<py::str>(values)) {
    throw py::type_error(std::string(what) + ": expected a number or a sequence of numbers, not " +
                         std::string(py::str(values.get_type().attr("__name__"))));
  }
  return py::iter(values);
}

std::array<double, 3> Spacing(const py::object& spacing) {
  if (spacing.is_none()) return {1.0, 1.0, 1.0};
  std::vector<double> values;
  for (const py::handle item : Iterate(spacing, "spacing")) values.push_back(Number(item, "spacing"));
  if (values.size() != 3) ThrowStatus(Status::InvalidArgument("spacing: expected (x, y, z)"));
  return {values[0], values[1], values[2]};
}

py::dict Ingest(const PyStore& self, const py::object& source, int64_t timestep, int metacell_size,
                const py::object& compress, uint64_t memory_budget, int threads, const py::object& spacing,
                const py::object& progress) {
  const std::shared_ptr<Store> store = self.Get();
  IngestOptions options;
  options.metacell_size = metacell_size;
  options.memory_budget = memory_budget;
  options.threads = threads;
  if (!compress.is_none()) {
    const std::string name = py::str(compress);
    const auto compression = ParseCompression(name);
    if (!compression) ThrowStatus(Status::InvalidArgument("compress '" + name + "': expected none or zstd"));
    options.compression = *compression;
  }
  // The array (held for the whole call) is read in place; a path is opened as the CLI opens it.
  std::optional<py::array> array;
  std::unique_ptr<VolumeSource> volume;
  if (py::isinstance<py::array>(source)) {
    array = py::reinterpret_borrow<py::array>(source);
    const VolumeInfo info = ValueOrThrow(ArrayVolumeInfo(*array, Spacing(spacing)));
    volume = NewBorrowedVolumeSource(info, array->data(), "numpy array");
  } else if (py::isinstance<py::str>(source) || py::hasattr(source, "__fspath__")) {
    if (!spacing.is_none()) ThrowStatus(Status::InvalidArgument("spacing: only for arrays (a file has its own)"));
    SourceSpec spec;
    spec.path = py::str(py::module_::import("os").attr("fspath")(source));
    spec.reader_memory = ReaderMemoryOfIngestBudget(memory_budget);
    volume = ValueOrThrow(OpenVolumeSource(DefaultFileSystem(), spec));
  } else {
    throw py::type_error("ingest: source must be a numpy array (z, y, x) or a path, not " +
                         std::string(py::str(source.get_type().attr("__name__"))));
  }
  std::atomic<bool> cancel{false};
  FlagProgress counter(cancel);
  Result<IngestResult> result = Status::Unsupported("not run");
  auto on_tick = [&] {
    if (!progress.is_none()) progress(counter.done(), counter.total());
  };
  ThrowIfError(CallInBackground(
      [&] {
        result = store->Ingest(timestep, volume.get(), options, &counter);
        return result.ok() ? Status::Ok() : result.status();
      },
      cancel, on_tick));
  if (!progress.is_none()) progress(counter.total(), counter.total());  // the step is published by now
  py::dict d;
  d["timestep"] = result->entry.timestep;
  d["metacells"] = result->entry.stats.metacells;
  d["input_bytes"] = result->input_bytes;
  d["seconds"] = result->seconds;
  d["external"] = result->external;
  d["buckets"] = result->buckets;
  return d;
}

PyMesh Query(const PyStore& self, int64_t timestep, double iso, bool normals, int threads, const std::string& io,
             const std::string& units) {
  if (units != "voxel" && units != "world") {
    ThrowStatus(Status::InvalidArgument("units '" + units + "': expected 'voxel' or 'world'"));
  }
  const std::shared_ptr<const Step> step = OpenForQuery(self, timestep, iso, io);
  QueryOptions options;
  options.normals = normals;
  options.threads = threads;
  std::atomic<bool> cancel{false};
  MemoryMeshSink mesh;
  std::unique_ptr<MeshSink> world;
  if (units == "world") world = ValueOrThrow(NewWorldUnitsMeshSink(&mesh, VoxelToWorld(step->info())));
  CancellableSink sink(world ? world.get() : &mesh, cancel);
  QueryStats stats;
  ThrowIfError(CallInBackground([&] { return QueryIsosurface(*step, iso, options, &sink, &stats); }, cancel));
  PyMesh out = WrapMesh(mesh.TakeMesh());
  out.stats = QueryStatsDict(timestep, iso, stats);
  return out;
}

// The step's value histogram recorded at ingest, with the keys of `info --histogram --json`;
// counts as a uint64 array.
py::dict Histogram(const PyStore& self, int64_t timestep) {
  const std::shared_ptr<Store> store = self.Get();
  Result<StepHistogram> histogram = Status::Unsupported("not read");
  {
    py::gil_scoped_release release;
    auto step = store->OpenStep(timestep);
    histogram = step.ok() ? (*step)->Histogram() : Result<StepHistogram>(step.status());
  }
  const StepHistogram h = ValueOrThrow(std::move(histogram));
  py::dict d;
  d["min"] = h.min;
  d["max"] = h.max;
  d["bin_lo"] = h.bin_lo;
  d["bin_width"] = h.bin_width;
  d["bins"] = h.counts.size();
  d["counts"] = py::array_t<uint64_t>(static_cast<py::ssize_t>(h.counts.size()), h.counts.data());
  return d;
}

py::list Count(const PyStore& self, int64_t timestep, const py::object& isos, int threads, const std::string& io) {
  // One number, or any iterable of numbers (numpy arrays and scalars included).
  std::vector<double> values;
  if (PyNumber_Check(isos.ptr())) {
    values.push_back(Number(isos, "count: isos"));
  } else {
    for (const py::handle item : Iterate(isos, "count: isos")) values.push_back(Number(item, "count: isos"));
  }
  QueryOptions options;
  options.threads = threads;
  py::list out;
  for (double iso : values) {
    const std::shared_ptr<const Step> step = OpenForQuery(self, timestep, iso, io);
    std::atomic<bool> cancel{false};
    CountingMeshSink counts;
    CancellableSink sink(&counts, cancel);
    QueryStats stats;
    ThrowIfError(CallInBackground([&] { return QueryIsosurface(*step, iso, options, &sink, &stats); }, cancel));
    out.append(QueryStatsDict(timestep, iso, stats));
  }
  return out;
}

}  // namespace

void BindStore(py::module_& m) {
  py::class_<PyStore, std::shared_ptr<PyStore>>(m, "Store",
                      "A voxstore store on disk: a time series of one volume's grid, laid out for isosurface "
                      "queries. Safe to use from several threads; long calls release the GIL and stop on Ctrl-C.")
      .def_static(
          "create", [](const py::object& path) { return std::make_shared<PyStore>(ValueOrThrow(Store::Create(py::str(path)))); },
          py::arg("path"),
          "The store at path, existing or not yet: the first ingest creates it and fixes its dataset.")
      .def_static(
          "open", [](const py::object& path) { return std::make_shared<PyStore>(ValueOrThrow(Store::Open(py::str(path)))); },
          py::arg("path"), "Opens an existing store (NotFoundError when path holds none).")
      .def_property_readonly("path", &PyStore::path)
      .def_property_readonly("closed", &PyStore::closed)
      .def_property_readonly(
          "timesteps", [](const PyStore& self) { return ValueOrThrow(self.Get()->Timesteps()); },
          "The published time steps, increasing.")
      .def(
          "info",
          [](const PyStore& self, std::optional<int64_t> timestep) {
            const std::shared_ptr<Store> store = self.Get();
            Result<StoreInfo> info = Status::Unsupported("not read");
            {
              py::gil_scoped_release release;
              info = store->Info(timestep);
            }
            return InfoDict(ValueOrThrow(std::move(info)));
          },
          py::arg("timestep") = py::none(), "The dataset and every step's figures: the fields of `voxstore info --json`.")
      .def(
          "verify",
          [](const PyStore& self, std::optional<int64_t> timestep) {
            const std::shared_ptr<Store> store = self.Get();
            Status verified;
            {
              py::gil_scoped_release release;
              verified = store->Verify(timestep);
            }
            ThrowIfError(verified);
          },
          py::arg("timestep") = py::none(),
          "Re-reads every chunk and index (of one step or all) and checks their checksums; raises CorruptionError "
          "naming the first damaged file.")
      .def("ingest", &Ingest, py::arg("source"), py::kw_only(), py::arg("timestep") = 0, py::arg("metacell_size") = 8,
           py::arg("compress") = py::none(), py::arg("memory_budget") = uint64_t{2} << 30, py::arg("threads") = 0,
           py::arg("spacing") = py::none(), py::arg("progress") = py::none(),
           "Ingests source as time step `timestep` (adding or replacing it). source: a C-contiguous numpy array "
           "indexed (z, y, x) of uint8, uint16, int16 or float32, read in place (a np.memmap larger than memory "
           "works), or a path the CLI reads (.raw with _XxYxZ_type, .nrrd, .nhdr, .mhd, ...). compress: None or "
           "'zstd'. progress: called as progress(done, total) while it runs (raising from it cancels the ingest, "
           "leaving the store as it was) and once more with done == total after the step is published. "
           "Returns a dict of figures.")
      .def("query", &Query, py::arg("timestep"), py::arg("iso"), py::kw_only(), py::arg("normals") = false,
           py::arg("threads") = 0, py::arg("io") = "direct", py::arg("units") = "voxel",
           "The isosurface value >= iso of a time step as a Mesh. io: how bricks are read, 'direct' (as the CLI), "
           "'mmap' or 'buffered'. units: 'voxel' (grid indices) or 'world' (through info()['world'], as "
           "`voxstore query --units world`).")
      .def("count", &Count, py::arg("timestep"), py::arg("isos"), py::kw_only(), py::arg("threads") = 0,
           py::arg("io") = "direct",
           "Counts the isosurface of each isovalue without keeping it: a list of dicts with the keys of "
           "`voxstore query --count-only --json`.")
      .def("histogram", &Histogram, py::arg("timestep"),
           "The step's value histogram, recorded at ingest (every voxel counted once; no pass over the data): "
           "a dict with the keys of `voxstore info --histogram --json`, counts a uint64 array. NotFoundError for a "
           "step written before histograms were recorded.")
      .def("close", &PyStore::Close, "Closes the store; later calls raise InvalidArgumentError. Meshes stay valid.")
      .def("__enter__", [](const py::object& self) { return self; })
      .def("__exit__", [](PyStore& self, const py::args&) { self.Close(); })
      .def("__repr__", [](const PyStore& self) {
        return "<voxstore.Store '" + self.path() + "'" + (self.closed() ? " closed" : "") + ">";
      });
}

}  // namespace voxstore::python
