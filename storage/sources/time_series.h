// A time series named on the command line: `--input 'run/step_%04d.nhdr' --timesteps 0:269` (one
// file per step, named by a printf pattern) or `--input scan.nii --timesteps 0:9` (the volumes of
// one 4-D NIfTI file or HDF5 dataset). Expands it into one SourceSpec per time step; opening and
// ingesting them is the caller's (tools/series_ingest.h). Pure functions of their arguments.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "voxstore/status.h"
#include "voxstore/volume_source.h"

namespace voxstore {

// Time steps first, first + stride, … up to last inclusive.
struct TimeRange {
  int64_t first = 0;
  int64_t last = 0;
  int64_t stride = 1;
  std::vector<int64_t> Steps() const;
};

// "A:B" (A to B inclusive), "A:B:S" (every S-th) or "A" (one step), with 0 <= A <= B <= 999999
// (the store's time steps) and S >= 1; InvalidArgument "--timesteps 'x': ..." otherwise.
Result<TimeRange> ParseTimeRange(const std::string& text);

// One step of a series: the time step it becomes and what to open for it.
struct SeriesStep {
  int64_t timestep = 0;
  SourceSpec spec;
};

// The steps of `spec` over `range`. When spec.path holds an integer conversion (number_pattern.h),
// step t reads the file the pattern formats t to (a slice stack's directory, with
// spec.slice_pattern); otherwise spec.path is one 4-D file and step t reads its volume t
// (spec.volume, so a volume beyond the file's is an error when that step is opened).
// InvalidArgument for a malformed pattern.
Result<std::vector<SeriesStep>> ExpandTimeSeries(const SourceSpec& spec, const TimeRange& range);

}  // namespace voxstore
