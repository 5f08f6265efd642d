// FragmentCloser: the one total order on fragments that the rasterizer's depth test and the
// compositor's merge share.
//
// A fragment is a pixel's (Z, R, G, B, A). The nearer depth wins; equal depths are broken by the
// smaller R, then G, B, A, so the winner at a pixel is the minimum of all its fragments under one
// total order, whatever order they arrive in. That is what makes a frame independent of triangle
// order and lets sort-last compositing of per-rank frames reproduce the single-process frame bit
// for bit. An empty pixel (Z = +inf, RGBA = 0) loses to every fragment. Values must not be NaN.
// Thread safety: a pure function.
#pragma once

namespace voxstore::render {

// True when fragment a (depth_a, rgba_a[0..3]) comes before fragment b in the total order.
inline bool FragmentCloser(float depth_a, const float* rgba_a, float depth_b, const float* rgba_b) {
  if (depth_a != depth_b) return depth_a < depth_b;
  for (int c = 0; c < 4; ++c) {
    if (rgba_a[c] != rgba_b[c]) return rgba_a[c] < rgba_b[c];
  }
  return false;
}

}  // namespace voxstore::render
