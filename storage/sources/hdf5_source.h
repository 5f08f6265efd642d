// HDF5 datasets (.h5, .hdf5, .he5), read with the HDF5 library (libhdf5).
//
// A dataset of rank 3 is a volume in C order (z, y, x: x fastest). A dataset of rank 4 is a time
// series: `time_axis` (0-3) names the axis that is time, `volume` picks the step along it, and the
// other three axes are z, y, x in that order. Sample types: uint8, int16, uint16, float32 in either
// byte order (the library converts). Contiguous and chunked datasets with any filter the library
// decodes (gzip, shuffle, ...): ReadSlices reads a hyperslab of z_count slices, and the dataset's
// chunk cache holds one layer of chunks (capped at `cache_cap`, 0: kMaxChunkCacheBytes; the
// source's MemoryBytes) so that thin slabs of a chunked dataset do not decode a chunk more than once. Spacing stays 1 (HDF5 has no standard
// attribute for it).
//
// Errors are one line naming the file and the dataset: a missing or wrong `dataset` lists the
// datasets of the file with their shapes and types ("f.h5: --dataset is required; the file holds
// /scan (64x64x32 uint16), ..."); other ranks and types are Unsupported.
//
// The library opens the file by path (outside FileSystem). The returned source owns the file's
// handles; it is not thread-safe, and the library is used from one thread at a time.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "voxstore/status.h"
#include "voxstore/volume_source.h"

namespace voxstore {

inline constexpr uint64_t kMaxChunkCacheBytes = uint64_t{512} << 20;

Result<std::unique_ptr<VolumeSource>> OpenHdf5Source(const std::string& path, const std::string& dataset,
                                                     int time_axis, int64_t volume, uint64_t cache_cap = 0);

}  // namespace voxstore
