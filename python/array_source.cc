#include "python/array_source.h"

#include <string>

namespace py = pybind11;

namespace voxstore::python {
namespace {

constexpr ScalarType kTypes[] = {ScalarType::kUint8, ScalarType::kUint16, ScalarType::kInt16, ScalarType::kFloat32};

std::string DtypeName(const py::dtype& dtype) { return py::str(static_cast<const py::handle&>(dtype)); }

}  // namespace

py::dtype DtypeOf(ScalarType type) {
  return VisitScalarType(type, []<typename T>() { return py::dtype::of<T>(); });
}

std::optional<ScalarType> ScalarTypeOfDtype(const py::dtype& dtype) {
  for (ScalarType type : kTypes) {
    // equal() is numpy's equivalence: '>u2' is not '<u2'.
    if (dtype.equal(DtypeOf(type))) return type;
  }
  return std::nullopt;
}

Result<ScalarType> ParseDtype(const py::handle& dtype) {
  py::dtype parsed;
  try {
    parsed = py::dtype::from_args(py::reinterpret_borrow<py::object>(dtype));
  } catch (const py::error_already_set&) {
    return Status::InvalidArgument("dtype " + std::string(py::repr(dtype)) +
                                   ": expected uint8, uint16, int16 or float32");
  }
  const auto type = ScalarTypeOfDtype(parsed);
  if (!type) {
    return Status::InvalidArgument("dtype " + DtypeName(parsed) + ": expected uint8, uint16, int16 or float32");
  }
  return *type;
}

Result<VolumeInfo> ArrayVolumeInfo(const py::array& array, const std::array<double, 3>& spacing) {
  if (array.ndim() != 3) {
    return Status::InvalidArgument("array of " + std::to_string(array.ndim()) +
                                   " dimensions: expected 3, indexed (z, y, x)");
  }
  const auto type = ScalarTypeOfDtype(array.dtype());
  if (!type) {
    return Status::InvalidArgument("array of dtype " + DtypeName(array.dtype()) +
                                   ": expected uint8, uint16, int16 or float32 (native byte order)");
  }
  if (!(array.flags() & py::array::c_style)) {
    return Status::InvalidArgument(
        "array is not C-contiguous: ingest reads it in place (pass np.ascontiguousarray(a) to copy it)");
  }
  VolumeInfo info;
  info.dims = {array.shape(2), array.shape(1), array.shape(0)};
  info.type = *type;
  info.spacing = spacing;
  VOXSTORE_RETURN_IF_ERROR(ValidateDims(info.dims, "array (x, y, z)"));
  return info;
}

}  // namespace voxstore::python
