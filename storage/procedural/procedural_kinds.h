// The constructors of the procedural kinds, one per file (internal to storage/procedural), and
// the pieces of a spec every kind needs. MakeProceduralSource() validates the spec first, so
// these REQUIRE a valid spec.
#pragma once

#include <memory>
#include <string>

#include "storage/procedural/procedural_source.h"

namespace voxstore::procedural {

// The VolumeInfo of the volume `spec` describes (spacing 1, 1, 1).
VolumeInfo SpecInfo(const ProceduralSpec& spec);
// "procedural rmi 64x64x64 uint8 seed 1 timestep 3 of 270".
std::string SpecDescription(const ProceduralSpec& spec);

std::unique_ptr<VolumeSource> NewRmiSource(const ProceduralSpec& spec);            // rmi_source.cc
std::unique_ptr<VolumeSource> NewSphereSource(const ProceduralSpec& spec);         // sphere_source.cc
std::unique_ptr<VolumeSource> NewMarschnerLobbSource(const ProceduralSpec& spec);  // marschner_lobb_source.cc
std::unique_ptr<VolumeSource> NewNoiseSource(const ProceduralSpec& spec);          // noise_source.cc

}  // namespace voxstore::procedural
