// Small synthetic volumes for the query tests, and their metacell records.
//
// Volume<T> holds samples in memory (x fastest). RandomVolume draws from a small set of values so
// that isovalues equal to data values and constant regions occur often; SphereVolume is the
// signed distance r − |p − c| (inside the sphere where it is >= 0). EncodeRecords cuts a volume
// into metacell records with the storage encoder (storage/metacell/metacell_encoder.h) and keeps
// the non-constant ones, as ingest does.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "voxstore/volume_info.h"
#include "storage/metacell/metacell_grid.h"

namespace voxstore::query::testing {

template <typename T>
struct Volume {
  Dims dims;
  std::vector<T> values;
  T at(int64_t x, int64_t y, int64_t z) const { return values[x + dims.x * (y + dims.y * z)]; }
  T& at(int64_t x, int64_t y, int64_t z) { return values[x + dims.x * (y + dims.y * z)]; }
};

// Samples drawn uniformly from {lo, lo + step, ..., lo + (levels − 1)·step}, then a random box set
// to the constant lo + step·(levels / 2).
template <typename T>
Volume<T> RandomVolume(Dims dims, uint32_t seed, double lo, double step, int levels);

// r − |p − center| per voxel.
Volume<float> SphereVolume(Dims dims, std::array<double, 3> center, double radius);

// Metacell records of the non-constant metacells, back to back, in id order.
struct Records {
  std::string bytes;
  size_t count = 0;
  size_t record_bytes = 0;
  const char* record(size_t i) const { return bytes.data() + i * record_bytes; }
};
template <typename T>
Records EncodeRecords(const Volume<T>& volume, int m);

// The records of `all` that are active for λ (vmin < λ <= vmax), as a query retrieves them.
template <typename T>
Records ActiveRecords(const Records& all, double iso);

// Number of cells of the volume with vmin < λ <= vmax.
template <typename T>
int64_t CountActiveCells(const Volume<T>& volume, double iso);

}  // namespace voxstore::query::testing
