#include "render/gradient.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "index/step/gradient_ranges.h"
#include "storage/base/parallel.h"

namespace voxstore::render {
namespace {

class GradientMagnitudeSource final : public BlockSource {
 public:
  GradientMagnitudeSource(PagedVolume* values, std::vector<index::ValueRange> ranges)
      : values_(values), ranges_(std::move(ranges)) {}
  const BlockGrid& grid() const override { return values_->grid(); }
  ScalarType type() const override { return ScalarType::kFloat32; }
  index::ValueRange range(uint32_t id) const override { return ranges_[id]; }
  Status ReadBlock(uint32_t id, float* out) const override { return ComputeGradientMagnitudes(values_, id, out); }
  size_t StoredBlockBytes() const override { return 0; }  // derived: the value blocks count the reads

 private:
  PagedVolume* values_;
  std::vector<index::ValueRange> ranges_;
};

}  // namespace

Status ComputeGradientMagnitudes(PagedVolume* values, uint32_t id, float* out) {
  const BlockGrid& grid = values->grid();
  const int b = grid.b(), side = grid.side();
  const auto coords = grid.Coords(id);
  const auto origin = grid.Origin(id);
  const Dims counts = grid.counts();
  const int64_t n[3] = {grid.dims().x, grid.dims().y, grid.dims().z};
  const int64_t g[3] = {counts.x, counts.y, counts.z};
  VOXSTORE_ASSIGN_OR_RETURN(auto self, values->cache().Get(id));
  // Face neighbours: [axis][0] the −1 block, [axis][1] the +1 block (null when absent).
  std::shared_ptr<const CachedBlock> nb[3][2];
  for (int a = 0; a < 3; ++a) {
    for (int s = 0; s < 2; ++s) {
      std::array<int64_t, 3> c = coords;
      c[a] += s ? 1 : -1;
      if (c[a] < 0 || c[a] >= g[a]) continue;
      VOXSTORE_ASSIGN_OR_RETURN(nb[a][s], values->cache().Get(grid.Id(c[0], c[1], c[2])));
    }
  }
  auto at = [&](const float* v, int x, int y, int z) { return double(v[x + side * (y + side * z)]); };
  for (int z = 0; z < side; ++z)
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side; ++x) {
        // Local coordinates of the vertex, clamped into the volume.
        int l[3] = {x, y, z};
        for (int a = 0; a < 3; ++a) l[a] = static_cast<int>(std::min<int64_t>(l[a], n[a] - 1 - origin[a]));
        double d[3];
        for (int a = 0; a < 3; ++a) {
          const int64_t global = origin[a] + l[a];
          double f[2];
          int64_t span = 0;
          for (int s = 0; s < 2; ++s) {
            const int64_t q = global + (s ? 1 : -1);
            int m[3] = {l[0], l[1], l[2]};
            if (q < 0 || q > n[a] - 1) {  // one-sided at the border: this vertex itself
              f[s] = at(self->values.data(), m[0], m[1], m[2]);
              continue;
            }
            ++span;
            m[a] += s ? 1 : -1;
            if (m[a] < 0) {
              m[a] = b - 1;
              f[s] = at(nb[a][0]->values.data(), m[0], m[1], m[2]);
            } else if (m[a] > b) {
              m[a] = 1;
              f[s] = at(nb[a][1]->values.data(), m[0], m[1], m[2]);
            } else {
              f[s] = at(self->values.data(), m[0], m[1], m[2]);
            }
          }
          d[a] = index::CentralDifference(f[0], f[1], static_cast<int>(span));
        }
        out[x + side * (y + side * z)] = index::GradientMagnitude(d[0], d[1], d[2]);
      }
  return Status::Ok();
}

Result<std::unique_ptr<BlockSource>> NewGradientMagnitudeSource(PagedVolume* values, int threads) {
  if (auto recorded = values->source().RecordedGradientRanges()) {
    return std::unique_ptr<BlockSource>(std::make_unique<GradientMagnitudeSource>(values, std::move(*recorded)));
  }
  return NewGradientMagnitudeSourceByPass(values, threads);
}

Result<std::unique_ptr<BlockSource>> NewGradientMagnitudeSourceByPass(PagedVolume* values, int threads) {
  const BlockGrid& grid = values->grid();
  std::vector<index::ValueRange> ranges(static_cast<size_t>(grid.total()));
  const int side = grid.side();
  VOXSTORE_RETURN_IF_ERROR(ParallelFor(grid.total(), 16, threads, [&](int64_t begin, int64_t end) -> Status {
    std::vector<float> block(grid.ValueCount());
    for (int64_t id = begin; id < end; ++id) {
      VOXSTORE_RETURN_IF_ERROR(ComputeGradientMagnitudes(values, static_cast<uint32_t>(id), block.data()));
      const auto cells = grid.CellExtent(static_cast<uint32_t>(id));
      index::ValueRange r;  // over the real vertices only
      for (int z = 0; z <= cells[2]; ++z)
        for (int y = 0; y <= cells[1]; ++y)
          for (int x = 0; x <= cells[0]; ++x) r.Extend(block[x + side * (y + side * z)]);
      ranges[id] = r;
    }
    return Status::Ok();
  }));
  return std::unique_ptr<BlockSource>(std::make_unique<GradientMagnitudeSource>(values, std::move(ranges)));
}

Result<std::unique_ptr<PagedVolume>> OpenGradientVolume(PagedVolume* values, size_t cache_budget_bytes, int threads) {
  VOXSTORE_ASSIGN_OR_RETURN(auto source, NewGradientMagnitudeSource(values, threads));
  return std::make_unique<PagedVolume>(std::move(source), cache_budget_bytes);
}

}  // namespace voxstore::render
