// Helpers shared by the procedural-source tests: make a source and read it whole.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

#include "storage/procedural/procedural_source.h"

namespace voxstore::testing {

inline ProceduralSpec Spec(const std::string& kind, Dims dims, ScalarType type = ScalarType::kUint8,
                           uint64_t seed = 1, int timestep = 0) {
  ProceduralSpec spec;
  spec.kind = kind;
  spec.dims = dims;
  spec.type = type;
  spec.seed = seed;
  spec.timestep = timestep;
  return spec;
}

// The whole volume's bytes, read `slab` slices at a time.
inline std::vector<char> ReadAllBytes(const ProceduralSpec& spec, int64_t slab = 0) {
  auto source = MakeProceduralSource(spec);
  EXPECT_TRUE(source.ok()) << source.status().message();
  if (!source.ok()) return {};
  const VolumeInfo& info = (*source)->info();
  std::vector<char> bytes(static_cast<size_t>(info.TotalBytes()));
  if (slab <= 0) slab = info.dims.z;
  for (int64_t z = 0; z < info.dims.z; z += slab) {
    const int64_t count = std::min(slab, info.dims.z - z);
    const Status s = (*source)->ReadSlices(z, count, bytes.data() + z * info.SliceBytes());
    EXPECT_TRUE(s.ok()) << s.message();
  }
  return bytes;
}

// The whole volume as samples of T (T must match spec.type).
template <typename T>
std::vector<T> ReadAll(const ProceduralSpec& spec) {
  const std::vector<char> bytes = ReadAllBytes(spec);
  std::vector<T> values(bytes.size() / sizeof(T));
  std::memcpy(values.data(), bytes.data(), values.size() * sizeof(T));
  return values;
}

}  // namespace voxstore::testing
