// Float4 / Int4: four floats or ints in one SIMD register, through the vector extension of GCC
// and Clang (element-wise operators, a scalar operand broadcast, [] for one lane), which compiles
// to SSE on x86-64 and NEON on ARM without intrinsics. The DVR sampler steps a sample's position,
// finds its cell and composites its colour four lanes at a time with them.
#pragma once

namespace voxstore::render {

using Float4 = float __attribute__((vector_size(16)));
using Int4 = int __attribute__((vector_size(16)));

// Four doubles (the DVR caster's box tests of a 2 × 2 ray group) and a comparison's result of them.
using Double4 = double __attribute__((vector_size(32)));
using Long4 = long long __attribute__((vector_size(32)));

// Bit r: lane r of m (a comparison's result, 0 or −1 per lane) is set — one movmskps on x86-64.
inline int LaneBits(Int4 m) {
#if defined(__SSE__)
  return __builtin_ia32_movmskps(reinterpret_cast<Float4>(m));
#else
  return (m[0] & 1) | (m[1] & 2) | (m[2] & 4) | (m[3] & 8);
#endif
}

// By reference: a 32-byte vector passed by value has another ABI with AVX than without (-Wpsabi).
inline int LaneBits(const Long4& m) {
#if defined(__SSE2__)
  using Long2 = long long __attribute__((vector_size(16)));
  using Double2 = double __attribute__((vector_size(16)));
  const Long2 low = __builtin_shufflevector(m, m, 0, 1), high = __builtin_shufflevector(m, m, 2, 3);
  return __builtin_ia32_movmskpd(reinterpret_cast<Double2>(low)) |
         (__builtin_ia32_movmskpd(reinterpret_cast<Double2>(high)) << 2);
#else
  return static_cast<int>((m[0] & 1) | (m[1] & 2) | (m[2] & 4) | (m[3] & 8));
#endif
}

// Lane r all ones where bit r of `bits` is set (LaneBits' inverse).
inline Int4 LanesOf(int bits) { return (Int4{1, 2, 4, 8} & bits) != 0; }

}  // namespace voxstore::render
