// NewStepBoxSource: any axis-aligned box of a published time step read back exactly, as a
// VolumeSource — the store gives back what it was given. Samples come from the metacells' records
// in the bricks (index/step/step_metacells.h) and, for constant metacells, from their value in the
// metacell map. ReadSlices() reads, per metacell layer it touches, only the metacells inside the
// box, in file order (StepMetacells::ReadMetacells); memory is the caller's slab and the reader's
// buffers, whatever the size of the box or of the volume.
// Thread safety: like every VolumeSource, one reader at a time; the step is shared, not copied.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "index/step/step_metacells.h"
#include "voxstore/status.h"
#include "voxstore/store.h"
#include "voxstore/volume_source.h"

namespace voxstore::index {

// The box `box` of `step` (each axis 0 <= lo < hi <= the volume's dims; one-line error otherwise).
// REQUIRES: !step->parts.empty() (the step has a metacell map).
Result<std::unique_ptr<VolumeSource>> NewStepBoxSource(std::shared_ptr<const StepMetacells> step,
                                                       const VoxelBox& box);

}  // namespace voxstore::index
