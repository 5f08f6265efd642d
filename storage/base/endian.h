// Byte-order helpers for reading files written on machines of either endianness.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "voxstore/scalar_type.h"

namespace voxstore {

inline constexpr Endian kNativeEndian = std::endian::native == std::endian::little ? Endian::kLittle : Endian::kBig;

// Reverses the bytes of each of `count` elements of `elem_size` bytes in place (elem_size 1, 2, 4, 8).
void SwapBytesInPlace(void* data, size_t count, size_t elem_size);

// Converts `count` elements stored with `from` byte order to native order, in place.
inline void ToNativeEndian(void* data, size_t count, size_t elem_size, Endian from) {
  if (from != kNativeEndian && elem_size > 1) SwapBytesInPlace(data, count, elem_size);
}

// Little-endian encode / decode of fixed-width integers into byte buffers (on-disk formats).
template <typename T>
void StoreLE(void* dst, T v) {
  if constexpr (std::endian::native == std::endian::big) SwapBytesInPlace(&v, 1, sizeof(T));
  std::memcpy(dst, &v, sizeof(T));
}
template <typename T>
T LoadLE(const void* src) {
  T v;
  std::memcpy(&v, src, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) SwapBytesInPlace(&v, 1, sizeof(T));
  return v;
}

}  // namespace voxstore
