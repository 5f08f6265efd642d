#include "index/step/step_histogram.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <mutex>
#include <type_traits>

#include "storage/base/endian.h"
#include "storage/base/parallel.h"
#include "storage/metacell/metacell_record.h"
#include "storage/store/blob_file.h"

namespace voxstore::index {
namespace {

constexpr size_t kHeaderBytes = 4 * sizeof(double) + sizeof(uint32_t);
// Largest bin count a payload may claim (one per 16-bit value).
constexpr uint32_t kMaxBins = 1u << 16;

// Counts the owned vertices (x < ex, y < ey, z < ez) of one record into `bins` through `bin_of`.
template <typename T, typename BinOf>
void CountRecord(const char* record, int side, const std::array<int, 3>& owned, std::vector<T>& values,
                 std::vector<uint64_t>& bins, const BinOf& bin_of) {
  RecordValues<T>(record, values.size(), values.data());
  for (int z = 0; z < owned[2]; ++z)
    for (int y = 0; y < owned[1]; ++y) {
      const T* row = values.data() + static_cast<size_t>(side) * (y + static_cast<size_t>(side) * z);
      for (int x = 0; x < owned[0]; ++x) ++bins[bin_of(row[x])];
    }
}

}  // namespace

StepHistogram EmptyStepHistogram(ScalarType type, double min, double max) {
  StepHistogram h;
  h.min = min;
  h.max = max;
  size_t bins = 1;
  if (type == ScalarType::kUint8) {
    h.bin_lo = 0;
    h.bin_width = 1;
    bins = 256;
  } else if (type == ScalarType::kFloat32) {
    h.bin_lo = min;
    if (max > min) {
      h.bin_width = (max - min) / kHistogramBins;
      bins = kHistogramBins;
    }
  } else {  // 16-bit integers: whole values per bin
    const double span = max - min + 1;
    h.bin_lo = min;
    h.bin_width = std::ceil(span / kHistogramBins);
    bins = static_cast<size_t>(std::ceil(span / h.bin_width));
  }
  h.counts.assign(bins, 0);
  return h;
}

size_t HistogramBin(const StepHistogram& h, double v) {
  if (h.bin_width <= 0) return 0;
  const double i = std::floor((v - h.bin_lo) / h.bin_width);
  if (!(i > 0)) return 0;  // below the first bin (NaN too): the first
  return std::min(h.counts.size() - 1, static_cast<size_t>(std::min(i, 1e18)));
}

StepHistogramBuilder::StepHistogramBuilder(const MetacellGrid& grid, ScalarType type, double min, double max,
                                           int threads)
    : grid_(grid), type_(type), threads_(ResolveThreads(threads)), histogram_(EmptyStepHistogram(type, min, max)) {
  // Integer samples: one table look-up per sample (every value of the type has its bin).
  VisitScalarType(type, [&]<typename T>() {
    if constexpr (!std::is_floating_point_v<T>) {
      const int64_t lo = std::numeric_limits<T>::lowest();
      bin_of_value_.resize(size_t{1} << (8 * sizeof(T)));
      for (size_t i = 0; i < bin_of_value_.size(); ++i) {
        bin_of_value_[i] = static_cast<uint32_t>(HistogramBin(histogram_, static_cast<double>(lo + static_cast<int64_t>(i))));
      }
    }
  });
}

uint64_t StepHistogramBuilder::OwnedVertices(uint32_t id) const {
  const auto c = grid_.Coords(id);
  const auto cells = grid_.CellExtent(id);
  const Dims g = grid_.counts();
  const int64_t last[3] = {g.x - 1, g.y - 1, g.z - 1};
  uint64_t n = 1;
  for (int a = 0; a < 3; ++a) n *= static_cast<uint64_t>(c[a] == last[a] ? cells[a] + 1 : grid_.m());
  return n;
}

Status StepHistogramBuilder::AddRecords(const char* records, uint64_t n) {
  const size_t rb = grid_.RecordBytes(type_);
  const Dims g = grid_.counts();
  std::mutex mu;
  const int64_t grain = std::max<int64_t>(1, static_cast<int64_t>(n) / threads_);
  return ParallelFor(static_cast<int64_t>(n), grain, threads_, [&](int64_t begin, int64_t end) -> Status {
    std::vector<uint64_t> bins(histogram_.counts.size(), 0);
    VisitScalarType(type_, [&]<typename T>() {
      std::vector<T> values(grid_.ValueCount());
      const auto bin_of = [&](T v) -> size_t {
        if constexpr (std::is_floating_point_v<T>) {
          return HistogramBin(histogram_, v);
        } else {
          return bin_of_value_[static_cast<size_t>(static_cast<int64_t>(v) - std::numeric_limits<T>::lowest())];
        }
      };
      for (int64_t i = begin; i < end; ++i) {
        const char* r = records + static_cast<size_t>(i) * rb;
        const uint32_t id = RecordId(r);
        const auto c = grid_.Coords(id);
        const auto cells = grid_.CellExtent(id);
        const std::array<int, 3> owned = {c[0] == g.x - 1 ? cells[0] + 1 : grid_.m(),
                                          c[1] == g.y - 1 ? cells[1] + 1 : grid_.m(),
                                          c[2] == g.z - 1 ? cells[2] + 1 : grid_.m()};
        CountRecord<T>(r, grid_.side(), owned, values, bins, bin_of);
      }
    });
    std::lock_guard<std::mutex> lock(mu);
    for (size_t b = 0; b < bins.size(); ++b) histogram_.counts[b] += bins[b];
    return Status::Ok();
  });
}

void StepHistogramBuilder::AddConstant(uint32_t id, double value) {
  histogram_.counts[HistogramBin(histogram_, value)] += OwnedVertices(id);
}

std::string EncodeStepHistogram(const StepHistogram& h) {
  std::string out(kHeaderBytes + h.counts.size() * sizeof(uint64_t), '\0');
  char* p = out.data();
  for (double d : {h.min, h.max, h.bin_lo, h.bin_width}) {
    StoreLE<double>(p, d);
    p += sizeof(double);
  }
  StoreLE<uint32_t>(p, static_cast<uint32_t>(h.counts.size()));
  p += sizeof(uint32_t);
  for (uint64_t c : h.counts) {
    StoreLE<uint64_t>(p, c);
    p += sizeof(uint64_t);
  }
  return out;
}

Result<StepHistogram> DecodeStepHistogram(std::string_view payload, uint64_t voxels, const std::string& path) {
  auto corrupt = [&](const std::string& what) { return Status::Corruption(path + ": " + what); };
  if (payload.size() < kHeaderBytes) {
    return corrupt(std::string("histogram of ") + std::to_string(payload.size()) + " bytes, expected at least " +
                   std::to_string(kHeaderBytes));
  }
  StepHistogram h;
  const char* p = payload.data();
  h.min = LoadLE<double>(p);
  h.max = LoadLE<double>(p + 8);
  h.bin_lo = LoadLE<double>(p + 16);
  h.bin_width = LoadLE<double>(p + 24);
  const uint32_t n = LoadLE<uint32_t>(p + 32);
  if (n == 0 || n > kMaxBins) return corrupt(std::string("histogram of ") + std::to_string(n) + " bins, expected 1..65536");
  if (payload.size() != kHeaderBytes + uint64_t{n} * sizeof(uint64_t)) {
    return corrupt(std::string("histogram of ") + std::to_string(n) + " bins in " + std::to_string(payload.size()) +
                   " bytes, expected " + std::to_string(kHeaderBytes + uint64_t{n} * sizeof(uint64_t)));
  }
  const bool finite = std::isfinite(h.min) && std::isfinite(h.max) && std::isfinite(h.bin_lo) &&
                      std::isfinite(h.bin_width);
  if (!finite || h.min > h.max || h.bin_width < 0 || (n > 1 && h.bin_width == 0)) {
    return corrupt("histogram range or bins not valid (min <= max, bin width >= 0, finite expected)");
  }
  h.counts.resize(n);
  uint64_t total = 0;
  for (uint32_t i = 0; i < n; ++i) {
    h.counts[i] = LoadLE<uint64_t>(p + kHeaderBytes + size_t{i} * sizeof(uint64_t));
    if (h.counts[i] > voxels - total) return corrupt(std::string("histogram counts more than ") + std::to_string(voxels) + " voxels");
    total += h.counts[i];
  }
  if (total != voxels) {
    return corrupt(std::string("histogram counts ") + std::to_string(total) + " voxels, expected " + std::to_string(voxels));
  }
  return h;
}

Result<StepHistogram> ReadStepHistogram(FileSystem* fs, const PartitionedStore& store, int64_t timestep) {
  VOXSTORE_ASSIGN_OR_RETURN(Catalog part, OpenPartitionCatalog(fs, store, 0));
  VOXSTORE_RETURN_IF_ERROR(CheckPartitionStep(store, 0, part, timestep));
  const std::string path = JoinPath(part.StepPath(*part.Find(timestep)), kHistogramFileName);
  if (!fs->FileExists(path)) {
    return Status::NotFound("time step " + std::to_string(timestep) + " of store " + store.catalog.dir() +
                            ": no histogram recorded (written by an earlier voxstore; ingest it again)");
  }
  VOXSTORE_ASSIGN_OR_RETURN(std::string payload, ReadBlobFile(fs, path, kHistogramBlobKind));
  return DecodeStepHistogram(payload, static_cast<uint64_t>(store.catalog.description().volume.dims.Voxels()), path);
}

}  // namespace voxstore::index
