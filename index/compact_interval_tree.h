// CompactIntervalTree: the span-space index of dissertation §4.2.2, and its stabbing query (§4.3).
//
// Built from the intervals (vmin, vmax, id) of the stored (non-constant) metacells. Each node has a
// split value (the lower median of the distinct endpoints of its subtree, see
// index/span_space_partition.h) and keeps the intervals with vmin <= split <= vmax; the others go
// to the left (vmax < split) or right (vmin > split) subtree. A node's intervals are grouped by
// distinct vmax into BRICKS, bricks in decreasing vmax, the metacells of a brick in increasing vmin
// (ties: increasing id). The node stores one index entry per brick: (vmax, smallest vmin, position,
// count). Nothing per metacell is stored in the index except, when built for a brick file with
// records_per_chunk R, the CHUNK SUMMARY: the vmin of every record of a brick whose position is a
// multiple of R (the first record of each data-file chunk that starts inside the brick), so that a
// case-2 prefix is known, before any read, to the chunk holding its last record.
//
// GLOBAL RECORD ORDER (how the ingest lays records out in the data file, RecordOrder()): nodes in
// pre-order (node, left subtree, right subtree), within a node its bricks in decreasing vmax, within
// a brick increasing vmin. A query visits nodes on one root-to-leaf path, and in pre-order every
// node precedes its descendants, so the ranges a query returns are in increasing file position: one
// forward sweep over the data file.
//
// ACTIVE RULE (DESIGN.md): a metacell is active for λ when vmin < λ <= vmax. At a node with split s:
//   λ > s (case 1, λ in the right subtree's range): every kept interval has vmin <= s < λ, so the
//     active ones are exactly the bricks with vmax >= λ — a prefix of the node's bricks, returned as
//     one whole range; the walk continues right (left intervals have vmax < s < λ).
//   λ <= s (case 2): every kept interval has vmax >= s >= λ, so a metacell is active iff vmin < λ: a
//     prefix of each brick whose smallest vmin is < λ (bricks whose smallest vmin >= λ are skipped
//     without I/O); with the chunk summary each prefix range is cut to the chunks holding its
//     active records. The walk continues left when λ < s and stops when λ == s (left intervals have
//     vmax < s = λ, right ones vmin > s = λ: none active). A NaN λ returns nothing.
//
// Thread safety: immutable after Build/Deserialize; Query may be called concurrently.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "voxstore/scalar_type.h"
#include "voxstore/status.h"
#include "storage/metacell/metacell_grid.h"

namespace voxstore::index {

// A run of records, in global record order, that a query must read.
struct BrickRange {
  uint64_t first_record = 0;
  // prefix_only == false: exactly record_count records, all active (case 1; adjacent whole bricks of
  // a node merged). prefix_only == true: one brick of record_count records, of which the active ones
  // are the leading records with vmin < λ; read from first_record while vmin < λ (case 2).
  uint64_t record_count = 0;
  bool prefix_only = false;
  // prefix_only and the tree has the chunk summary: record_count is cut at the end of the chunk
  // (of records_per_chunk() records, counted from record 0) holding the last active record, so
  // every record of the range outside its last chunk is active.
  bool bounded = false;
  // Lower bounds over the range's records: every record has vmax >= vmax and vmin >= smallest_vmin
  // (for a single brick: its vmax and its smallest vmin).
  double vmax = 0;
  double smallest_vmin = 0;
};

struct CompactIntervalTreeStats {
  uint64_t nodes = 0;
  uint64_t entries = 0;             // index entries = non-empty bricks
  uint64_t records = 0;             // metacells indexed
  uint64_t distinct_intervals = 0;  // N: distinct (vmin, vmax) pairs
  uint64_t distinct_endpoints = 0;  // n: distinct values among all vmin and vmax
  uint64_t serialized_bytes = 0;    // Serialize().size()
};

class CompactIntervalTree {
 public:
  struct Node {
    double split = 0;
    int64_t left = -1, right = -1;  // indices into nodes(), -1 when absent
    uint64_t first_entry = 0;       // the node's bricks are entries()[first_entry, first_entry + entry_count)
    uint64_t entry_count = 0;
  };
  struct Entry {
    double vmax = 0;
    double smallest_vmin = 0;
    uint64_t position = 0;  // index of the brick's first record in the global record order
    uint64_t count = 0;     // records in the brick
    // The brick's chunk summary is boundary_vmins()[first_boundary, first_boundary +
    // BoundaryCount(position, count, records_per_chunk())).
    uint64_t first_boundary = 0;
  };

  CompactIntervalTree() = default;  // empty: no intervals, every query returns nothing

  // Builds the tree. `type` is the store's sample type: endpoints are serialized at its width.
  // `records_per_chunk` is that of the brick file the records go to (0: no chunk summary).
  // REQUIRES: vmin <= vmax, no NaN, endpoints representable in `type`, ids distinct.
  static CompactIntervalTree Build(std::vector<MetacellInterval> intervals, ScalarType type,
                                   uint32_t records_per_chunk = 0);
  // Records at positions that are positive multiples of `records_per_chunk` strictly inside
  // [position, position + count) (0 when records_per_chunk is 0).
  static uint64_t BoundaryCount(uint64_t position, uint64_t count, uint32_t records_per_chunk);

  // Metacell ids in global record order. Only a built tree knows them (the ids live in the records,
  // not in the index): empty after Deserialize.
  const std::vector<uint32_t>& RecordOrder() const { return record_order_; }

  // Replaces *out with the ranges covering exactly the metacells with vmin < lambda <= vmax (after
  // each prefix_only range is cut at the first record with vmin >= lambda); no range without an
  // active metacell; ranges in increasing first_record, disjoint.
  void Query(double lambda, std::vector<BrickRange>* out) const;

  // Compact little-endian bytes (format version 2, docs/store_format.md); endpoints at the width of
  // type(). Deserialize also reads version 1 (no chunk summary; records_per_chunk() is 0).
  std::string Serialize() const;
  // Parses Serialize()'s bytes. Every field is bounds- and consistency-checked; malformed bytes give
  // a one-line Corruption error naming `what`, a type other than `type` an InvalidArgument error.
  static Result<CompactIntervalTree> Deserialize(std::string_view bytes, ScalarType type, const std::string& what);

  ScalarType type() const { return type_; }
  const std::vector<Node>& nodes() const { return nodes_; }  // pre-order; nodes()[0] is the root
  const std::vector<Entry>& entries() const { return entries_; }
  // Chunk size the summary was built for; 0 when the tree has none.
  uint32_t records_per_chunk() const { return records_per_chunk_; }
  // The chunk summary of every brick, in entry order (see Entry::first_boundary).
  const std::vector<double>& boundary_vmins() const { return boundary_vmins_; }
  uint64_t record_count() const { return records_; }
  CompactIntervalTreeStats stats() const;

 private:
  uint64_t SerializedSize() const;  // == Serialize().size(), without serializing

  ScalarType type_ = ScalarType::kUint8;
  std::vector<Node> nodes_;
  std::vector<Entry> entries_;
  uint32_t records_per_chunk_ = 0;
  std::vector<double> boundary_vmins_;
  std::vector<uint32_t> record_order_;
  uint64_t records_ = 0;
  uint64_t distinct_intervals_ = 0;
  uint64_t distinct_endpoints_ = 0;
};

}  // namespace voxstore::index
