#include "index/step/gradient_ranges.h"

#include <algorithm>
#include <array>
#include <limits>

#include "storage/base/endian.h"
#include "storage/base/parallel.h"
#include "storage/metacell/metacell_record.h"
#include "storage/store/zstd_frame.h"

namespace voxstore::index {
namespace {

constexpr size_t kRangeBytes = 2 * sizeof(float);
constexpr int kZstdLevel = 1;

// A metacell's vertices with one layer of face neighbours: local coordinates −1 … m + 1 per axis.
class PaddedCube {
 public:
  explicit PaddedCube(int m) : s_(m + 3), v_(static_cast<size_t>(s_) * s_ * s_) {}
  size_t Index(int x, int y, int z) const {
    return (x + 1) + static_cast<size_t>(s_) * ((y + 1) + static_cast<size_t>(s_) * (z + 1));
  }
  float& at(int x, int y, int z) { return v_[Index(x, y, z)]; }
  const float* data() const { return v_.data(); }
  int stride(int axis) const { return axis == 0 ? 1 : axis == 1 ? s_ : s_ * s_; }

 private:
  int s_;
  std::vector<float> v_;
};

// Vertex (x, y, z) of a record of side `side` (sizeof(T) is the type's ScalarSize).
template <typename T>
float RecordAt(const char* record, int side, int x, int y, int z) {
  constexpr size_t kValues = MetacellGrid::kHeaderIdBytes + 2 * sizeof(T);
  const size_t index = x + static_cast<size_t>(side) * (y + static_cast<size_t>(side) * z);
  return static_cast<float>(LoadLE<T>(record + kValues + index * sizeof(T)));
}
// A record's (vmin, vmax).
template <typename T>
ValueRange RecordRange(const char* record) {
  return {static_cast<float>(RecordVmin<T>(record)), static_cast<float>(RecordVmax<T>(record))};
}

// Per local coordinate along one axis: the offsets of the two neighbours in the padded cube (0 for
// one beyond the volume: the vertex itself) and 1 / span (exact: span is 1 or 2).
struct AxisStencil {
  static constexpr int kMaxSide = 17;  // m <= 16
  std::array<ptrdiff_t, kMaxSide> minus, plus;
  std::array<double, kMaxSide> inverse_span;
  AxisStencil(int64_t origin, int64_t n, int m, int stride) {
    for (int l = 0; l <= m; ++l) {
      const bool has_minus = origin + l > 0, has_plus = origin + l < n - 1;
      minus[l] = has_minus ? -stride : 0;
      plus[l] = has_plus ? stride : 0;
      const int span = int{has_minus} + int{has_plus};
      inverse_span[l] = span > 0 ? 1.0 / span : 0.0;
    }
  }
};

}  // namespace

GradientRangeBuilder::GradientRangeBuilder(const MetacellGrid& grid, ScalarType type, int threads)
    : grid_(grid), type_(type), threads_(ResolveThreads(threads)), ranges_(static_cast<size_t>(grid.total())) {}

uint64_t GradientRangeBuilder::MemoryBytes(const MetacellGrid& grid, ScalarType type) {
  const Dims g = grid.counts();
  return static_cast<uint64_t>(g.x * g.y) * (grid.RecordBytes(type) + sizeof(ValueRange)) +
         static_cast<uint64_t>(grid.dims().x * grid.dims().y) * sizeof(float);
}

Status GradientRangeBuilder::AddLayer(int64_t layer, const char* records, size_t count) {
  const Dims g = grid_.counts();
  const size_t rb = grid_.RecordBytes(type_);
  if (layer != prev_layer_ + 1 || count != static_cast<size_t>(g.x * g.y)) {
    return Status::InvalidArgument("gradient ranges: layer " + std::to_string(layer) + " of " + std::to_string(count) +
                            " records out of order");
  }
  if (prev_layer_ >= 0) {
    VOXSTORE_RETURN_IF_ERROR(FinishLayer(records));
    // The plane z = m·layer − 1 is vertex z = m − 1 of the finished layer (a full one: it has a successor).
    const int m = grid_.m();
    const int64_t nx = grid_.dims().x, ny = grid_.dims().y;
    below_.resize(static_cast<size_t>(nx * ny));
    VisitScalarType(type_, [&]<typename T>() {
      for (int64_t y = 0; y < ny; ++y) {
        const int64_t b = std::min<int64_t>(y / m, g.y - 1);
        for (int64_t x = 0; x < nx; ++x) {
          const int64_t a = std::min<int64_t>(x / m, g.x - 1);
          const char* r = prev_.data() + static_cast<size_t>(a + g.x * b) * rb;
          below_[x + nx * y] = RecordAt<T>(r, grid_.side(), static_cast<int>(x - m * a), static_cast<int>(y - m * b), m - 1);
        }
      }
    });
  }
  if (prev_layer_ >= 0) {
    below_ranges_.resize(count);
    VisitScalarType(type_, [&]<typename T>() {
      for (size_t i = 0; i < count; ++i) below_ranges_[i] = RecordRange<T>(prev_.data() + i * rb);
    });
  }
  prev_.assign(records, records + count * rb);
  prev_layer_ = layer;
  return Status::Ok();
}

Result<std::vector<ValueRange>> GradientRangeBuilder::Finish() {
  if (prev_layer_ != grid_.counts().z - 1) {
    return Status::InvalidArgument("gradient ranges: " + std::to_string(prev_layer_ + 1) + " layers seen, expected " +
                            std::to_string(grid_.counts().z));
  }
  VOXSTORE_RETURN_IF_ERROR(FinishLayer(nullptr));
  std::vector<char>().swap(prev_);
  std::vector<float>().swap(below_);
  std::vector<ValueRange>().swap(below_ranges_);
  return std::move(ranges_);
}

Status GradientRangeBuilder::FinishLayer(const char* next) {
  const Dims g = grid_.counts();
  const int m = grid_.m(), side = grid_.side();
  const size_t rb = grid_.RecordBytes(type_);
  const int64_t n[3] = {grid_.dims().x, grid_.dims().y, grid_.dims().z};
  const int64_t c = prev_layer_;
  const int64_t per_layer = g.x * g.y;
  const int64_t grain = std::max<int64_t>(1, per_layer / (4 * threads_));
  return ParallelFor(per_layer, grain, threads_, [&](int64_t begin, int64_t end) -> Status {
    PaddedCube p(m);
    VisitScalarType(type_, [&]<typename T>() {
      std::vector<T> values(grid_.ValueCount());
      for (int64_t i = begin; i < end; ++i) {
        const int64_t a = i % g.x, b = i / g.x;
        const uint32_t id = grid_.Id(a, b, c);
        const auto cells = grid_.CellExtent(id);
        const char* self = prev_.data() + static_cast<size_t>(i) * rb;
        auto record = [&](int64_t aa, int64_t bb) { return prev_.data() + static_cast<size_t>(aa + g.x * bb) * rb; };
        // A constant metacell whose face neighbours are constant with its value: every difference is 0.
        const ValueRange own = RecordRange<T>(self);
        if (own.vmin == own.vmax) {
          auto same = [&](const ValueRange& r) { return r.vmin == own.vmin && r.vmax == own.vmin; };
          const bool flat = (a == 0 || same(RecordRange<T>(record(a - 1, b)))) &&
                            (a + 1 == g.x || same(RecordRange<T>(record(a + 1, b)))) &&
                            (b == 0 || same(RecordRange<T>(record(a, b - 1)))) &&
                            (b + 1 == g.y || same(RecordRange<T>(record(a, b + 1)))) &&
                            (c == 0 || same(below_ranges_[i])) &&
                            (next == nullptr || same(RecordRange<T>(next + static_cast<size_t>(i) * rb)));
          if (flat) {
            ranges_[id] = ValueRange{0, 0};
            continue;
          }
        }
        // Face neighbours, where they exist (a vertex whose neighbour is missing never reads them).
        auto face = [&](int x, int y, int z, float v) { p.at(x, y, z) = v; };
        for (int u = 0; u <= m; ++u)
          for (int v = 0; v <= m; ++v) {
            if (a > 0) face(-1, u, v, RecordAt<T>(record(a - 1, b), side, m - 1, u, v));
            if (a + 1 < g.x) face(m + 1, u, v, RecordAt<T>(record(a + 1, b), side, 1, u, v));
            if (b > 0) face(u, -1, v, RecordAt<T>(record(a, b - 1), side, u, m - 1, v));
            if (b + 1 < g.y) face(u, m + 1, v, RecordAt<T>(record(a, b + 1), side, u, 1, v));
            if (c > 0) {
              const int64_t x = std::min(m * a + u, n[0] - 1), y = std::min(m * b + v, n[1] - 1);
              face(u, v, -1, below_[x + n[0] * y]);
            }
            if (next != nullptr) face(u, v, m + 1, RecordAt<T>(next + static_cast<size_t>(i) * rb, side, u, v, 1));
          }
        RecordValues<T>(self, values.size(), values.data());
        for (int z = 0; z <= m; ++z)
          for (int y = 0; y <= m; ++y)
            for (int x = 0; x <= m; ++x) p.at(x, y, z) = static_cast<float>(values[x + side * (y + side * z)]);
        const AxisStencil sx(m * a, n[0], m, p.stride(0)), sy(m * b, n[1], m, p.stride(1)),
            sz(m * c, n[2], m, p.stride(2));
        const float* v = p.data();
        // The range of the squared magnitudes, then their roots: sqrt and the cast to float are
        // monotonic, so this is the range of GradientMagnitude() with one root per metacell.
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (int z = 0; z <= cells[2]; ++z)
          for (int y = 0; y <= cells[1]; ++y) {
            const float* row = v + p.Index(0, y, z);
            for (int x = 0; x <= cells[0]; ++x) {
              const float* q = row + x;
              const double dx = (double{q[sx.plus[x]]} - double{q[sx.minus[x]]}) * sx.inverse_span[x];
              const double dy = (double{q[sy.plus[y]]} - double{q[sy.minus[y]]}) * sy.inverse_span[y];
              const double dz = (double{q[sz.plus[z]]} - double{q[sz.minus[z]]}) * sz.inverse_span[z];
              const double squared = dx * dx + dy * dy + dz * dz;
              lo = std::min(lo, squared);
              hi = std::max(hi, squared);
            }
          }
        ranges_[id] = ValueRange{MagnitudeOfSquare(lo), MagnitudeOfSquare(hi)};
      }
    });
    return Status::Ok();
  });
}

Result<std::string> EncodeGradientRanges(const std::vector<ValueRange>& ranges) {
  std::string raw(ranges.size() * kRangeBytes, '\0');
  for (size_t i = 0; i < ranges.size(); ++i) {
    StoreLE<float>(raw.data() + i * kRangeBytes, ranges[i].vmin);
    StoreLE<float>(raw.data() + i * kRangeBytes + sizeof(float), ranges[i].vmax);
  }
  // Runs of equal ranges (constant regions: (0, 0)) are common; zstd's fastest levels find them.
  return CompressZstdFrame(raw, kZstdLevel);
}

Result<std::vector<ValueRange>> DecodeGradientRanges(std::string_view payload, uint64_t metacells,
                                                     const std::string& path) {
  VOXSTORE_ASSIGN_OR_RETURN(std::string raw, DecompressZstdFrame(payload, metacells * kRangeBytes, path));
  std::vector<ValueRange> ranges(static_cast<size_t>(metacells));
  for (size_t i = 0; i < ranges.size(); ++i) {
    ValueRange r{LoadLE<float>(raw.data() + i * kRangeBytes), LoadLE<float>(raw.data() + i * kRangeBytes + sizeof(float))};
    const bool empty = r == ValueRange{};
    if (!empty && !(r.vmin <= r.vmax && r.vmin >= 0)) {
      return Status::Corruption(path + ": gradient range of metacell " + std::to_string(i) +
                                " not valid (0 <= min <= max expected)");
    }
    ranges[i] = r;
  }
  return ranges;
}

}  // namespace voxstore::index
