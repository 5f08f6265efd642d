// How a query spends QueryOptions::memory_budget (voxstore/query.h): the brick reader's buffers
// (requests in flight and free pooled buffers) come off it first; half the rest is for the batches
// of records in flight (the queued ones, the one being triangulated and the one being filled, each
// pinning up to twice batch_bytes of read buffers), the other half for the mesh merger and output
// buffers. Thread safety: a pure function.
#pragma once

#include <cstddef>

#include "storage/store/brick_file_reader.h"
#include "voxstore/query.h"
#include "voxstore/status.h"

namespace voxstore::query {

// The batch size that keeps a query with `options` on a step read with `reader` inside its budget
// (at most options.batch_bytes); kInvalidArgument naming the least workable budget otherwise.
Result<size_t> BatchBytesWithinBudget(const QueryOptions& options, const BrickReaderOptions& reader);

}  // namespace voxstore::query
