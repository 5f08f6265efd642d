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
#include "query/mesh_sink.h"
#include "voxstore/status.h"

namespace voxstore::query {

struct QueryOptions {
  bool normals = false;
  int threads = 0;                      // triangulation threads; 0 = all hardware threads
  size_t batch_bytes = size_t{4} << 20; // records handed from the reader to the triangulation at once
                                        // (the first batches of a query are smaller, see the .cc)
  int queue_batches = 4;                // batches in flight between reader and triangulation
  bool triangulate = true;              // false: retrieve the active records only (I/O benchmarks)
};

struct QueryStats {
  uint64_t active_metacells = 0;
  uint64_t ranges = 0;            // brick ranges the index returned
  uint64_t bytes_read = 0;        // bytes requested from the brick file
  uint64_t active_bytes = 0;      // active_metacells × record bytes (what an ideal read would fetch)
  uint64_t requests = 0;          // read requests issued
  uint64_t triangles = 0, vertices = 0;
  int64_t active_cells = 0;
  double retrieval_seconds = 0;      // reader thread: index walk + reads + checksums + decompression
  double triangulation_seconds = 0;  // extractor time outside the sink
  double output_seconds = 0;         // time inside the sink (writing the mesh)
  double total_seconds = 0;          // wall time of the whole query
};

// Checks that λ is a finite value inside the range of `type` (one-line error naming it otherwise).
Status ValidateIsovalue(double iso, ScalarType type);

// Runs the query and finishes the sink on success (with triangulate == false the sink gets
// nothing and is not finished; stats count the retrieval only). On failure (a corrupt chunk, a sink error) the
// sink is not finished, so a file sink leaves no partial mesh behind.
Status RunIsosurfaceQuery(const index::TimeStep& step, double iso, const QueryOptions& options, MeshSink* sink,
                          QueryStats* stats);

}  // namespace voxstore::query
