// Float4 / Int4: four floats or ints in one SIMD register, through the vector extension of GCC
// and Clang (element-wise operators, a scalar operand broadcast, [] for one lane), which compiles
// to SSE on x86-64 and NEON on ARM without intrinsics. The DVR sampler steps a sample's position,
// finds its cell and composites its colour four lanes at a time with them.
#pragma once

namespace voxstore::render {

using Float4 = float __attribute__((vector_size(16)));
using Int4 = int __attribute__((vector_size(16)));

}  // namespace voxstore::render
