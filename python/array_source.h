// numpy arrays as volumes: which arrays an ingest reads in place, and the dtype of each sample type.
#pragma once

#include <pybind11/numpy.h>

#include <array>
#include <optional>

#include "voxstore/scalar_type.h"
#include "voxstore/status.h"
#include "voxstore/volume_info.h"

namespace voxstore::python {

// The numpy dtype of `type` (native byte order).
pybind11::dtype DtypeOf(ScalarType type);
// The sample type of `dtype`; nullopt for any other dtype, and for a non-native byte order.
std::optional<ScalarType> ScalarTypeOfDtype(const pybind11::dtype& dtype);
// Parses "uint8", np.uint16, np.dtype('int16'), ... into a sample type (InvalidArgument otherwise).
Result<ScalarType> ParseDtype(const pybind11::handle& dtype);

// The volume `array` holds when an ingest may read it in place: 3-D, indexed (z, y, x),
// C-contiguous, of uint8, uint16, int16 or float32 in native byte order, every axis at least 2.
// InvalidArgument with one line saying what is wrong otherwise.
Result<VolumeInfo> ArrayVolumeInfo(const pybind11::array& array, const std::array<double, 3>& spacing);

}  // namespace voxstore::python
