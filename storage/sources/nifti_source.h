// NIfTI-1 and NIfTI-2 volumes (.nii, .nii.gz, and .hdr + .img pairs, also Analyze 7.5), read with
// the NIfTI reference library (libnifti2, which reads both versions).
//
// The library parses the header (by path, outside FileSystem); the samples are streamed through
// FileSystem like every other format (gzip restarts when asked to go back). Supported datatypes:
// uint8, int16, uint16, float32, either byte order. A 4-D file is a time series: `volume` picks
// volume t (dim[4] volumes, one time step each). scl_slope / scl_inter are applied when they
// change values (slope 0 means none, as the standard says); the samples then become int16 when the
// mapped range of the stored integer type fits, float32 otherwise (rescaled_source.h). Spacing is
// |pixdim[1..3]| (1 where it is 0). Errors are one line naming the file and what was expected.
//
// The returned source owns its data file; it is not thread-safe.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "voxstore/status.h"
#include "voxstore/file_system.h"
#include "voxstore/volume_source.h"

namespace voxstore {

// Built only with libnifti2 (VOXSTORE_WITH_NIFTI); without it OpenVolumeSource refuses .nii files.
Result<std::unique_ptr<VolumeSource>> OpenNiftiSource(FileSystem* fs, const std::string& path,
                                                      int64_t volume);

}  // namespace voxstore
