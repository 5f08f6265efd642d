// Interval sets for the index tests: metacell intervals of small synthetic volumes (through the real
// encoder, as the ingest gets them) and random interval sets with many ties.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include "voxstore/scalar_type.h"
#include "storage/metacell/metacell_encoder.h"
#include "storage/metacell/metacell_record.h"
#include "tests/support/memory_volume_source.h"

namespace voxstore::testing {

// A smooth field plus noise, quantized to `type` over [lo, hi]; the box x, y < n/3 is constant, so
// some metacells are constant and left out.
inline std::vector<char> SyntheticVolume(Dims d, ScalarType type, uint32_t seed, double lo, double hi) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> noise(-0.15, 0.15);
  std::vector<char> bytes(static_cast<size_t>(d.Voxels()) * ScalarSize(type));
  VisitScalarType(type, [&]<typename T>() {
    T* v = reinterpret_cast<T*>(bytes.data());
    for (int64_t z = 0; z < d.z; ++z) {
      for (int64_t y = 0; y < d.y; ++y) {
        for (int64_t x = 0; x < d.x; ++x) {
          double f = 0.5 + 0.35 * std::sin(0.21 * x + seed) * std::cos(0.17 * y) + 0.1 * std::sin(0.3 * z) + noise(rng);
          if (x < d.x / 3 && y < d.y / 3) f = 0.5;
          f = lo + std::clamp(f, 0.0, 1.0) * (hi - lo);
          if constexpr (!std::is_floating_point_v<T>) f = std::round(f);
          v[x + d.x * (y + d.y * z)] = static_cast<T>(f);
        }
      }
    }
  });
  return bytes;
}

// The intervals of the non-constant metacells of `volume`, in id order.
inline std::vector<MetacellInterval> StoredIntervals(const VolumeInfo& info, std::vector<char> volume, int m) {
  MemoryVolumeSource source(info, std::move(volume));
  const MetacellGrid grid(info.dims, m);
  std::vector<MetacellInterval> out;
  const Status s = ForEachMetacellLayer(&source, grid, nullptr, [&](int64_t, const char* records, size_t count) {
    for (size_t r = 0; r < count; ++r) {
      const char* rec = records + r * grid.RecordBytes(info.type);
      if (!IsConstantRecord(rec, info.type)) out.push_back(RecordInterval(rec, info.type));
    }
    return Status::Ok();
  });
  EXPECT_TRUE(s.ok()) << s.message();
  return out;
}

// The value range the synthetic volumes of `type` use.
inline std::pair<double, double> SyntheticRange(ScalarType type) {
  switch (type) {
    case ScalarType::kUint8: return {0, 255};
    case ScalarType::kUint16: return {100, 1100};
    case ScalarType::kInt16: return {-2000, 2000};
    case ScalarType::kFloat32: break;
  }
  return {-1, 1};
}

// `count` random integer intervals in [0, range], ids 0.., with many equal endpoints and pairs.
inline std::vector<MetacellInterval> RandomIntervals(size_t count, int range, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> value(0, range);
  std::vector<MetacellInterval> out;
  for (size_t i = 0; i < count; ++i) {
    int a = value(rng), b = value(rng);
    if (a > b) std::swap(a, b);
    out.push_back({static_cast<double>(a), static_cast<double>(b), static_cast<uint32_t>(i)});
  }
  return out;
}

}  // namespace voxstore::testing
