// CompositeFrames: sort-last compositing of the ranks' partial frames by depth with binary swap
// (dissertation §4.4.3; Ma et al. 1994), over the Communicator seam.
//
// Every rank brings the frame it rasterized from its own triangles (all of one size). Ranks
// beyond the largest power of two P <= size fold first: rank r >= P sends its whole frame to rank
// r − P and sits out. Then, in log2 P rounds, each of the P ranks exchanges half of the pixel range
// it holds with the partner whose rank differs in bit k and merges the half it keeps, so each
// ends with 1/P of the frame composited; rank 0 gathers the pieces. Pixels merge by
// FragmentCloser (render/raster/fragment_order.h), the rasterizer's own total order, so the
// composite equals the frame rasterized from all triangles in one process, bit for bit.
// Messages use tags kCompositeTagFirst..kCompositeTagFirst + 40 (200-240 of the 200-299 range of
// compositing) and carry floats in the machine's byte order: ranks must share an architecture.
// A peer that never answers turns into the communicator's timeout error; call AgreeOnStatus
// afterwards so every rank reports the same outcome.
// Thread safety: one call per rank, each on its rank's thread.
#pragma once

#include <cstdint>

#include "render/image.h"
#include "storage/base/communicator.h"

namespace voxstore::render {

inline constexpr int kCompositeTagFirst = 200;

struct CompositeStats {
  double seconds = 0;       // wall time of this rank's part, fold to gather
  uint64_t bytes_sent = 0;  // payload this rank sent
  int swap_rounds = 0;      // log2 P for ranks that swapped, 0 for a rank that folded
  bool folded = false;      // sent its frame to a partner and sat out
};

// Rank 0 returns the composited frame; the other ranks return an empty (0 × 0) Image. A frame of
// another size than rank 0's, or a malformed message, is an error naming the rank.
Result<Image> CompositeFrames(Communicator& comm, Image frame, CompositeStats* stats = nullptr);

}  // namespace voxstore::render
