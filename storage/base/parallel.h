// ParallelFor: the one way voxstore spreads a loop over cores.
//
// Work items [0, n) are handed out dynamically, `grain` at a time, to `threads` threads (0 = all
// hardware threads). fn(begin, end) must be safe to call concurrently for disjoint ranges.
// Returns when all items are done. The first non-OK Status returned by fn stops the hand-out and is
// returned.
#pragma once

#include <cstdint>
#include <functional>

#include "voxstore/status.h"

namespace voxstore {

// Number of threads `threads` means (0 → std::thread::hardware_concurrency(), at least 1).
int ResolveThreads(int threads);

Status ParallelFor(int64_t n, int64_t grain, int threads,
                   const std::function<Status(int64_t begin, int64_t end)>& fn);

}  // namespace voxstore
