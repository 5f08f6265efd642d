// RunIsosurfaceQuery: the (time step, λ) query of dissertation §4.3 — walk the compact interval
// tree, read the active bricks and brick prefixes with long sequential reads, and triangulate the
// active metacells as they arrive.
//
// A reader thread issues the reads (one BrickFileReader::ReadRanges over all ranges, several
// requests in flight: whole ranges for case 1, prefixes cut at the first record with vmin >= λ
// for case 2) and hands batches of records through a bounded queue to
// the calling thread, which feeds them to an IsosurfaceExtractor that spreads the triangulation
// over all cores. Records are not copied: a batch is a list of views of the read buffers
// (BrickFileReader::ReadRangeViews). Reads thus overlap with triangulation, and memory stays at
// queue_batches × 2 × batch_bytes of pinned read buffers plus the reader's requests in flight and
// the extractor's own (query/isosurface.h).
// Ownership: borrows the step and the sink. Thread safety: several queries may run at once on one
// TimeStep (its reader is thread-safe); each query has its own sink.
#pragma once

#include <cstdint>

#include "index/step/time_step_reader.h"
#include "query/isosurface.h"
#include "voxstore/query.h"
#include "voxstore/status.h"

namespace voxstore::query {

// Runs the query and finishes the sink on success (with triangulate == false the sink gets
// nothing and is not finished; stats count the retrieval only). On failure (a corrupt chunk, a sink error) the
// sink is not finished, so a file sink leaves no partial mesh behind.
Status RunIsosurfaceQuery(const index::TimeStep& step, double iso, const QueryOptions& options, MeshSink* sink,
                          QueryStats* stats);

}  // namespace voxstore::query
