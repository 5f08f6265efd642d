// RmiInterface: the interface between the two fluids of the "rmi" kind at one time step
// (internal to storage/procedural): a height field ζ = H(x, y), in normalized units (a voxel
// coordinate divided by the unit length, the largest dimension − 1).
//
// H = mid + amplitude · g(N(x, y)), where N ∈ (−1, 1) is a soft-clipped superposition of plane
// waves periodic in x and y (wave numbers counted per period of the volume): 8 long modes
// (1–4 waves per period) and 40 short modes (6–96 waves), amplitudes falling with the wave
// number, random directions, phases and amplitudes drawn from the seed. Modes above 16 waves
// switch on progressively as τ goes from 0 to 1 (the structure gets finer); modes with a
// wavelength under 4 voxels are left out. g makes the interface asymmetric, like the real data:
// narrow spikes of heavy fluid reaching 1.25 · amplitude up, broad bubbles of light fluid reaching
// 0.8 · amplitude down.
//
// Cost: O(nx · ny · modes) once per time step, in parallel; memory nx · ny floats.
// Thread safety: immutable after Build(); readers may share it.
#pragma once

#include <cstdint>
#include <vector>

#include "voxstore/volume_info.h"

namespace voxstore::procedural {

class RmiInterface {
 public:
  // Highest reach of g above and below the mean, in units of `amplitude`.
  static constexpr float kSpikeReach = 1.25f;
  static constexpr float kBubbleReach = 0.8f;

  // Computes H for volume `dims` at time τ ∈ [0, 1]; `mid` and `amplitude` are in normalized units.
  static RmiInterface Build(const Dims& dims, uint64_t seed, double tau, double mid, double amplitude,
                            int threads);

  // H(x, y) for x = 0 .. nx − 1.
  const float* Row(int64_t y) const { return height_.data() + y * nx_; }
  // The least and greatest H on row y.
  float RowMin(int64_t y) const { return row_min_[static_cast<size_t>(y)]; }
  float RowMax(int64_t y) const { return row_max_[static_cast<size_t>(y)]; }

 private:
  int64_t nx_ = 0;
  std::vector<float> height_, row_min_, row_max_;
};

}  // namespace voxstore::procedural
