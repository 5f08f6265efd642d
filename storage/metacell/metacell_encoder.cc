#include "storage/metacell/metacell_encoder.h"

#include <algorithm>
#include <array>
#include <string>
#include <type_traits>
#include <vector>

#include "storage/base/parallel.h"
#include "storage/metacell/metacell_record.h"

namespace voxstore {
namespace {

// Encodes metacell (a, b) of a layer whose z_count slices start at `slices` (x fastest, then y).
// Returns false when a NaN sample was met; *nan_at then holds its voxel coordinates.
template <typename T>
bool EncodeMetacell(const T* slices, int64_t z_count, const MetacellGrid& grid, int64_t a, int64_t b,
                    uint32_t id, char* record, std::array<int64_t, 3>* nan_at) {
  const Dims d = grid.dims();
  const int m = grid.m();
  const int64_t ox = a * m, oy = b * m;
  T lo = slices[oy * d.x + ox], hi = lo;
  bool has_nan = false;
  size_t index = 0;
  for (int k = 0; k <= m; ++k) {
    const int64_t z = std::min<int64_t>(k, z_count - 1);
    for (int j = 0; j <= m; ++j) {
      const int64_t y = std::min<int64_t>(oy + j, d.y - 1);
      const T* row = slices + (z * d.y + y) * d.x;
      for (int i = 0; i <= m; ++i, ++index) {
        const T v = row[std::min<int64_t>(ox + i, d.x - 1)];
        if constexpr (std::is_floating_point_v<T>) {
          if (v != v && !has_nan) {
            has_nan = true;
            *nan_at = {std::min<int64_t>(ox + i, d.x - 1), y, z};
          }
        }
        if (v < lo) lo = v;
        if (v > hi) hi = v;
        StoreRecordValue<T>(record, index, v);
      }
    }
  }
  StoreRecordHeader<T>(record, id, lo, hi);
  return !has_nan;
}

template <typename T>
Status EncodeAllLayers(VolumeSource* source, const MetacellGrid& grid, Progress* progress,
                       const MetacellLayerFn& fn, const MetacellEncodeOptions& options) {
  const Dims d = grid.dims();
  const Dims g = grid.counts();
  const int m = grid.m();
  const int64_t slice_voxels = d.SliceVoxels();
  const size_t record_bytes = grid.RecordBytes(ScalarTypeOf<T>::value);
  const int64_t per_layer = g.x * g.y;
  const int threads = ResolveThreads(options.threads);
  const int64_t grain = std::max<int64_t>(1, per_layer / (8 * threads));

  std::vector<T> slices(static_cast<size_t>(m + 1) * slice_voxels);
  std::vector<char> records(static_cast<size_t>(per_layer) * record_bytes);
  progress->Start(static_cast<uint64_t>(source->info().TotalBytes()));

  for (int64_t c = 0; c < g.z; ++c) {
    if (progress->Cancelled()) {
      return Status::Cancelled(source->Describe() + ": metacell encoding cancelled at layer " + std::to_string(c));
    }
    const int64_t z0 = c * m;
    const int64_t z_count = std::min<int64_t>(z0 + m, d.z - 1) - z0 + 1;
    // Layer c > 0 starts with the last slice of layer c - 1 (always a full layer: only the top one is
    // partial), which is kept instead of read again.
    int64_t first_new = 0;
    if (c > 0) {
      std::copy_n(slices.begin() + m * slice_voxels, slice_voxels, slices.begin());
      first_new = 1;
    }
    const int64_t read_count = z_count - first_new;
    VOXSTORE_RETURN_IF_ERROR(
        source->ReadSlices(z0 + first_new, read_count, slices.data() + first_new * slice_voxels));
    progress->Advance(static_cast<uint64_t>(read_count * source->info().SliceBytes()));

    VOXSTORE_RETURN_IF_ERROR(ParallelFor(per_layer, grain, threads, [&](int64_t begin, int64_t end) {
      for (int64_t r = begin; r < end; ++r) {
        const int64_t a = r % g.x, b = r / g.x;
        std::array<int64_t, 3> nan_at{};
        if (!EncodeMetacell<T>(slices.data(), z_count, grid, a, b, grid.Id(a, b, c),
                               records.data() + r * record_bytes, &nan_at)) {
          return Status::InvalidArgument(source->Describe() + ": sample (" + std::to_string(nan_at[0]) + ", " +
                                         std::to_string(nan_at[1]) + ", " + std::to_string(z0 + nan_at[2]) +
                                         ") is NaN; expected finite or infinite values");
        }
      }
      return Status::Ok();
    }));
    VOXSTORE_RETURN_IF_ERROR(fn(c, records.data(), static_cast<size_t>(per_layer)));
  }
  return Status::Ok();
}

}  // namespace

Status ForEachMetacellLayer(VolumeSource* source, const MetacellGrid& grid, Progress* progress,
                            const MetacellLayerFn& fn, const MetacellEncodeOptions& options) {
  const VolumeInfo& info = source->info();
  if (!(info.dims == grid.dims())) {
    return Status::InvalidArgument(source->Describe() + ": volume is " + DimsToString(info.dims) +
                                   " but the metacell grid was made for " + DimsToString(grid.dims()));
  }
  VOXSTORE_RETURN_IF_ERROR(MetacellGrid::Validate(grid.dims(), grid.m()));
  if (progress == nullptr) progress = NoProgress();
  return VisitScalarType(info.type, [&]<typename T>() {
    return EncodeAllLayers<T>(source, grid, progress, fn, options);
  });
}

}  // namespace voxstore
