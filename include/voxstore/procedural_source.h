// Procedural volumes (voxstore synth): synthetic VolumeSources computed on demand, for tests,
// benchmarks and demos at any size (2048 × 2048 × 1920 and beyond) without a file on disk.
//
// Every kind computes a field u(x, y, z) in [0, 1] and stores it as a sample of the requested type:
// float32 keeps u itself; an integer type stores round(lo + u·(hi − lo)) clamped to [lo, hi], with
// lo/hi the type's range (uint8 0..255, uint16 0..65535, int16 −32768..32767). Kinds:
//
//   "rmi"             imitates one time step of the Richtmyer–Meshkov instability data (dissertation
//                     §1.1, §4.7): heavy fluid (u = 1) below, light fluid (u = 0) above along z, a
//                     mixing zone of bubbles and spikes around an interface perturbed by long- and
//                     short-wavelength modes (random amplitudes and phases from the seed). The zone
//                     widens with the time step and its structure gets finer (more modes and
//                     turbulent noise octaves switch on). Away from the zone the fluids are constant,
//                     so about half the metacells are constant, as in the real data.
//   "sphere"          a linear distance field: u = 1 − |p − c| / R, c the centre, R its distance to a corner.
//   "marschner-lobb"  the Marschner–Lobb test signal, f_M = 6, α = 0.25 (1994).
//   "noise"           white noise: u = an independent hashed value in [0, 1) per voxel; it depends
//                     on the seed and the time step. (Integer types: the two end values come up half
//                     as often as the others, because of rounding.)
//
// Every kind is a pure function of (kind, dims, type, seed, timestep, timesteps) and the voxel
// position: the same spec gives identical bytes whatever the slab size or thread count.
// Memory: the slab the caller asks for; "rmi" also holds its interface height field
// (nx · ny floats, 16 MiB at 2048²), computed once when the source is made.
// Thread safety: a source is used by one caller at a time (VolumeSource's contract); ReadSlices
// itself spreads the work over `threads` cores with ParallelFor.
#pragma once


#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "voxstore/scalar_type.h"
#include "voxstore/status.h"
#include "voxstore/volume_info.h"
#include "voxstore/volume_source.h"

namespace voxstore {

struct ProceduralSpec {
  std::string kind;  // one of ProceduralKinds()
  Dims dims;         // every dimension >= 2
  ScalarType type = ScalarType::kUint8;
  uint64_t seed = 1;
  // The time step to compute, in [0, timesteps). "rmi" evolves with τ = timestep / (timesteps − 1)
  // (τ = 0 when timesteps == 1); "noise" draws fresh values per step; the others ignore it.
  int timestep = 0;
  int timesteps = 270;  // length of the simulated run (the RMI data has 270)
  int threads = 0;      // cores ReadSlices uses; 0 = all
};

// The kind names MakeProceduralSource accepts, in the order help texts list them.
const std::vector<std::string>& ProceduralKinds();

// Makes the source `spec` describes. Fails with InvalidArgument naming the field for an unknown
// kind, dimensions below 2 (or overflowing), a time step outside [0, timesteps), or threads < 0.
// For "rmi" this computes the interface height field (O(nx · ny · modes), in parallel).
Result<std::unique_ptr<VolumeSource>> MakeProceduralSource(const ProceduralSpec& spec);

}  // namespace voxstore
