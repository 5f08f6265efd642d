// Metacell record accessors: read and write the fields of one encoded metacell record.
//
// The record layout is the one documented in storage/metacell/metacell_grid.h:
//   uint32 id | T vmin | T vmax | T values[(m+1)^3]   (little-endian, x fastest, then y, then z)
// These helpers are the only code that knows the byte offsets; the encoder, the ingest and the
// query all go through them. `record` points at the first byte of a record; records are not
// aligned, so every access is a memcpy plus a byte swap on big-endian hosts.
// Thread safety: pure functions over caller-owned bytes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "storage/base/endian.h"
#include "voxstore/scalar_type.h"
#include "storage/metacell/metacell_grid.h"

namespace voxstore {

inline uint32_t RecordId(const char* record) { return LoadLE<uint32_t>(record); }

template <typename T>
T RecordVmin(const char* record) {
  return LoadLE<T>(record + MetacellGrid::VminOffset());
}

template <typename T>
T RecordVmax(const char* record) {
  return LoadLE<T>(record + MetacellGrid::VmaxOffset(ScalarTypeOf<T>::value));
}

// Value of vertex `index` (0 <= index < grid.ValueCount(), x fastest).
template <typename T>
T RecordValue(const char* record, size_t index) {
  return LoadLE<T>(record + MetacellGrid::ValuesOffset(ScalarTypeOf<T>::value) + index * sizeof(T));
}

// Decodes the first `count` vertex values into out[0, count).
template <typename T>
void RecordValues(const char* record, size_t count, T* out) {
  const char* values = record + MetacellGrid::ValuesOffset(ScalarTypeOf<T>::value);
  std::memcpy(out, values, count * sizeof(T));
  ToNativeEndian(out, count, sizeof(T), Endian::kLittle);
}

// The record's span-space interval, endpoints widened to double.
inline MetacellInterval RecordInterval(const char* record, ScalarType type) {
  return VisitScalarType(type, [&]<typename T>() {
    return MetacellInterval{static_cast<double>(RecordVmin<T>(record)),
                            static_cast<double>(RecordVmax<T>(record)), RecordId(record)};
  });
}

// True when all vertices of the record are equal (vmin == vmax): such metacells are never active
// and are left out of the span-space layout.
inline bool IsConstantRecord(const char* record, ScalarType type) {
  return VisitScalarType(type, [&]<typename T>() { return RecordVmin<T>(record) == RecordVmax<T>(record); });
}

// Writes the header fields; the values are written by the caller (or by StoreRecordValue).
template <typename T>
void StoreRecordHeader(char* record, uint32_t id, T vmin, T vmax) {
  StoreLE<uint32_t>(record, id);
  StoreLE<T>(record + MetacellGrid::VminOffset(), vmin);
  StoreLE<T>(record + MetacellGrid::VmaxOffset(ScalarTypeOf<T>::value), vmax);
}

template <typename T>
void StoreRecordValue(char* record, size_t index, T value) {
  StoreLE<T>(record + MetacellGrid::ValuesOffset(ScalarTypeOf<T>::value) + index * sizeof(T), value);
}

}  // namespace voxstore
