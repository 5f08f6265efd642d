#include "tests/query/test_volumes.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "storage/metacell/metacell_encoder.h"
#include "storage/metacell/metacell_record.h"
#include "tests/support/memory_volume_source.h"

namespace voxstore::query::testing {

template <typename T>
Volume<T> RandomVolume(Dims dims, uint32_t seed, double lo, double step, int levels) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> level(0, levels - 1);
  Volume<T> volume{dims, std::vector<T>(static_cast<size_t>(dims.Voxels()))};
  for (T& v : volume.values) v = static_cast<T>(lo + step * level(rng));
  const std::array<int64_t, 3> n = {dims.x, dims.y, dims.z};
  std::array<int64_t, 3> begin, end;
  for (int a = 0; a < 3; ++a) {
    begin[a] = std::uniform_int_distribution<int64_t>(0, n[a] - 1)(rng);
    end[a] = std::uniform_int_distribution<int64_t>(begin[a], n[a] - 1)(rng) + 1;
  }
  const T constant = static_cast<T>(lo + step * (levels / 2));
  for (int64_t z = begin[2]; z < end[2]; ++z) {
    for (int64_t y = begin[1]; y < end[1]; ++y) {
      for (int64_t x = begin[0]; x < end[0]; ++x) volume.at(x, y, z) = constant;
    }
  }
  return volume;
}

Volume<float> SphereVolume(Dims dims, std::array<double, 3> center, double radius) {
  Volume<float> volume{dims, std::vector<float>(static_cast<size_t>(dims.Voxels()))};
  for (int64_t z = 0; z < dims.z; ++z) {
    for (int64_t y = 0; y < dims.y; ++y) {
      for (int64_t x = 0; x < dims.x; ++x) {
        const double dx = x - center[0], dy = y - center[1], dz = z - center[2];
        volume.at(x, y, z) = static_cast<float>(radius - std::sqrt(dx * dx + dy * dy + dz * dz));
      }
    }
  }
  return volume;
}

template <typename T>
Records EncodeRecords(const Volume<T>& volume, int m) {
  const MetacellGrid grid(volume.dims, m);
  const ScalarType type = ScalarTypeOf<T>::value;
  VolumeInfo info;
  info.dims = volume.dims;
  info.type = type;
  auto source = voxstore::testing::MemoryVolumeSource::FromSamples(info, volume.values);
  Records records;
  records.record_bytes = grid.RecordBytes(type);
  const Status status = ForEachMetacellLayer(&source, grid, nullptr, [&](int64_t, const char* layer, size_t count) {
    for (size_t i = 0; i < count; ++i) {
      const char* record = layer + i * records.record_bytes;
      if (IsConstantRecord(record, type)) continue;
      records.bytes.append(record, records.record_bytes);
      ++records.count;
    }
    return Status::Ok();
  });
  EXPECT_TRUE(status.ok()) << status.message();
  return records;
}

template <typename T>
Records ActiveRecords(const Records& all, double iso) {
  Records active;
  active.record_bytes = all.record_bytes;
  for (size_t i = 0; i < all.count; ++i) {
    const double vmin = RecordVmin<T>(all.record(i)), vmax = RecordVmax<T>(all.record(i));
    if (vmin < iso && iso <= vmax) {
      active.bytes.append(all.record(i), all.record_bytes);
      ++active.count;
    }
  }
  return active;
}

template <typename T>
int64_t CountActiveCells(const Volume<T>& volume, double iso) {
  int64_t active = 0;
  for (int64_t z = 0; z + 1 < volume.dims.z; ++z) {
    for (int64_t y = 0; y + 1 < volume.dims.y; ++y) {
      for (int64_t x = 0; x + 1 < volume.dims.x; ++x) {
        double lo = volume.at(x, y, z), hi = lo;
        for (int c = 0; c < 8; ++c) {
          const double v = volume.at(x + (c & 1), y + ((c >> 1) & 1), z + (c >> 2));
          lo = std::min(lo, v);
          hi = std::max(hi, v);
        }
        active += lo < iso && iso <= hi;
      }
    }
  }
  return active;
}

#define VOXSTORE_INSTANTIATE(T)                                                     \
  template Volume<T> RandomVolume<T>(Dims, uint32_t, double, double, int);          \
  template Records EncodeRecords<T>(const Volume<T>&, int);                        \
  template Records ActiveRecords<T>(const Records&, double);                       \
  template int64_t CountActiveCells<T>(const Volume<T>&, double);
VOXSTORE_INSTANTIATE(uint8_t)
VOXSTORE_INSTANTIATE(uint16_t)
VOXSTORE_INSTANTIATE(int16_t)
VOXSTORE_INSTANTIATE(float)
#undef VOXSTORE_INSTANTIATE

}  // namespace voxstore::query::testing
