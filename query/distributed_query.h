// Distributed isosurface queries over a partitioned store (dissertation §4.4; DESIGN.md, query
// --json under MPI): rank r of a communicator opens partition r only and answers its share of a
// (t, λ) query with the ordinary single-process query (query/isosurface_query.h) into its own mesh
// sink; statistics are gathered to rank 0 with the load-balance figures of §4.4.2.
//
// Every phase ends with AgreeOnStatus, so a failure on any rank (a missing or corrupt partition, an
// interrupted ingest, p different from the store's partition count, a write error) makes every
// rank return the same one-line error, and no wait is unbounded (the communicator's timeout).
// GatherPieces streams every rank's finished PLY piece into one sink on rank 0 in bounded memory.
// Tags 100-199 of the communicator belong to this file.
// Ownership: borrows the communicator, file system and sinks. Thread safety: one call at a time per
// communicator (its rank's thread).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "index/step/time_step_reader.h"
#include "query/isosurface_query.h"
#include "voxstore/query.h"
#include "storage/base/communicator.h"
#include "voxstore/file_system.h"
#include "voxstore/store.h"

namespace voxstore::query {

// Load balance of one query (§4.4.2): active metacells per rank against the bound 2·sqrt(N/p).
struct BalanceStats {
  uint64_t metacells = 0;  // N: stored metacells of the step over all partitions
  uint64_t max_active = 0, min_active = 0;
  double bound = 0;  // 2·sqrt(N/p)
  uint64_t max_minus_min() const { return max_active - min_active; }
};

struct DistributedQueryResult {
  QueryStats local;                // this rank's query
  std::vector<QueryStats> ranks;   // rank 0 only: every rank's, by rank
  QueryStats total;                // rank 0 only: counts summed, seconds the slowest rank's
  BalanceStats balance;            // rank 0 only
};

// One rank's share of a time step: the opened step and its partition comm.rank().
struct RankStep {
  std::shared_ptr<const Step> step;
  const index::TimeStep* partition = nullptr;  // owned by `step`
};

// Every rank opens `timestep` of `store` and its partition comm.rank(). All ranks return the same
// error when any rank fails, e.g. "store S has 4 partitions; run 4 ranks, not 2". A plain store
// counts as one partition.
Result<RankStep> OpenRankStep(Communicator& comm, const Store& store, int64_t timestep,
                              const OpenStepOptions& options = {});

// Runs the (step, iso) query of this rank into `sink` (which RunIsosurfaceQuery finishes on
// success), agrees on the outcome and gathers the statistics to rank 0. A non-OK return is the
// same on every rank; the caller then discards what its sink published.
Status RunDistributedQuery(Communicator& comm, const index::TimeStep& step, double iso, const QueryOptions& options,
                           MeshSink* sink, DistributedQueryResult* result);

// Streams the PLY piece each rank wrote at `piece_path` (a PlyWriter file on that rank's file system)
// into `root_sink` on rank 0 (ignored elsewhere; finished on success). Rank 0 pulls chunks of about
// chunk_bytes from the ranks in turn — first every rank's vertices, then every rank's triangles,
// renumbered to the vertices' places in the sink — so memory stays at one chunk whatever the mesh
// size and no rank waits longer than one round of chunks for its next request. The same Status on
// every rank. REQUIRES: every rank runs the same binary (statistics travel as raw structs).
Status GatherPieces(Communicator& comm, FileSystem* fs, const std::string& piece_path, MeshSink* root_sink,
                    size_t chunk_bytes = size_t{1} << 20);

}  // namespace voxstore::query
