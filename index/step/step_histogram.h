// The value histogram of a time step (voxstore::StepHistogram, voxstore/store.h): counted by the
// ingest from the records it writes and the constant metacells' values, stored in the step's
// `histogram` blob file (docs/store_format.md, "Histogram file").
//
// Every voxel is counted once: metacell (a, b, c) owns the vertices of local coordinate 0 … m − 1
// along each axis (0 … its cell extent at the +x/+y/+z faces of the grid), so the vertices it
// shares with its +1 neighbours are counted by them. The bins (StepHistogram documents them)
// follow from the sample type and the step's [min, max], known after the first pass.
// Thread safety: the builder is used from one thread (AddRecords spreads its work itself); the
// codec functions are pure.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "index/step/partitioned_reader.h"
#include "storage/metacell/metacell_grid.h"
#include "voxstore/scalar_type.h"
#include "voxstore/status.h"
#include "voxstore/store.h"

namespace voxstore::index {

inline constexpr char kHistogramFileName[] = "histogram";
inline constexpr char kHistogramBlobKind[] = "hist";
// Bins of a 16-bit or float32 histogram (at most).
inline constexpr int kHistogramBins = 4096;

// The empty histogram of a step of `type` whose samples lie in [min, max]: its bins, zero counts.
StepHistogram EmptyStepHistogram(ScalarType type, double min, double max);
// Bin of sample `v` (StepHistogram's rule).
size_t HistogramBin(const StepHistogram& h, double v);

class StepHistogramBuilder {
 public:
  // [min, max]: the step's range (every metacell's vmin and vmax).
  StepHistogramBuilder(const MetacellGrid& grid, ScalarType type, double min, double max, int threads);

  // Counts the vertices that each of the `n` records owns.
  Status AddRecords(const char* records, uint64_t n);
  // Counts the vertices that constant metacell `id` (every vertex `value`) owns.
  void AddConstant(uint32_t id, double value);
  const StepHistogram& histogram() const { return histogram_; }

 private:
  uint64_t OwnedVertices(uint32_t id) const;
  MetacellGrid grid_;
  ScalarType type_;
  int threads_;
  StepHistogram histogram_;
  std::vector<uint32_t> bin_of_value_;  // integer types: the bin of each value of the type
};

// The histogram file's payload (little-endian): f64 min, max, bin_lo, bin_width; u32 bin count n;
// u64 counts[n].
std::string EncodeStepHistogram(const StepHistogram& h);
// Parses a payload; the counts must add up to `voxels`. One-line errors prefixed with `path`.
Result<StepHistogram> DecodeStepHistogram(std::string_view payload, uint64_t voxels, const std::string& path);

// The recorded histogram of `timestep` of `store` (partition 0's copy in a partitioned store):
// kNotFound "... no histogram recorded ..." for a step of an earlier voxstore, kCorruption naming
// the file for a damaged one.
Result<StepHistogram> ReadStepHistogram(FileSystem* fs, const PartitionedStore& store, int64_t timestep);

}  // namespace voxstore::index
