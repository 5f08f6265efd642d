// RescaledSource: a VolumeSource that maps every sample v of another source to slope·v + intercept
// (NIfTI scl_slope/scl_inter, DICOM Rescale Slope/Intercept), as samples of a wider type when the
// mapped values need one.
//
// Internal to storage/sources. Owns the wrapped source. Not thread-safe. A read of z_count slices
// of a wider output type holds one slab of the stored samples besides the caller's buffer.
#pragma once

#include <memory>
#include <string>

#include "voxstore/scalar_type.h"
#include "voxstore/volume_source.h"

namespace voxstore {

// True when (slope, intercept) changes values: slope is not 1 (a slope of 0 or NaN means "no
// scaling" in NIfTI and counts as 1) or intercept is not 0.
bool IsRescaling(double slope, double intercept);

// The type that holds slope·v + intercept for every v of `stored`: `stored` itself when nothing
// changes; when slope and intercept are integers and the stored type is an integer one, int16 if
// the mapped range of its values fits int16, else uint16 if it fits uint16; float32 otherwise. The values' range is the type's, or
// with `stored_bits` > 0 that of so many bits (DICOM BitsStored; signed when the type is).
ScalarType RescaledType(ScalarType stored, double slope, double intercept, int stored_bits = 0);

// Wraps `stored` (any type); info() is stored's with type RescaledType(...); Describe() is
// `description`. Integer outputs are rounded to nearest (and clamped to the type, for stored values
// outside `stored_bits`).
std::unique_ptr<VolumeSource> NewRescaledSource(std::unique_ptr<VolumeSource> stored, double slope,
                                                double intercept, std::string description,
                                                int stored_bits = 0);

}  // namespace voxstore
