// ExtractIsosurface: the isosurface λ of a set of metacell records, as a shared-vertex triangle
// mesh streamed to a MeshSink (DESIGN.md; dissertation §4.3, triangulation of active metacells).
//
// A thin entry point over named stages (STYLE.md, practice 8): per record, MetacellTriangulator
// runs LoadRecord → ClassifyCells → EmitVertices → EmitTriangles into a batch; batches of
// `records_per_batch` records run on all cores (ParallelFor); MeshMerger then numbers the
// vertices globally (deduplicating those on metacell faces by edge id) and streams each batch to
// the sink, in batch order, so the output is the same for any thread count.
// The mesh has exactly one vertex per intersected grid edge, including across metacell
// boundaries, so it is watertight wherever the surface is closed inside the volume. Its triangle
// and vertex counts equal vtkFlyingEdges3D's on the same volume and λ (query/marching_cubes.h).
// Records: grid.RecordBytes(type of T) bytes each, back to back (storage/metacell/metacell_grid.h),
// with distinct ids; inactive records may be included and add nothing.
// Memory: O(records_per_batch × threads) batches in flight plus the merger's open face vertices.
// IsosurfaceExtractor accepts the records in several Add() calls (as a query reads them from
// disk), each of one or several spans of records (the read buffers they arrived in), and keeps
// its vertex map across them. An Add() of few records is cut into smaller work items (at least
// kWorkItemsPerAdd where it has that many records), so that a small query still uses every core;
// the cut depends only on the records, so the output is the same for any thread count.
// Ownership: borrows the sink and the progress; both must outlive the extractor.
// Thread safety: one thread drives an extractor; it spreads the work itself.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <vector>

#include "query/mesh_merger.h"
#include "voxstore/query.h"
#include "query/metacell_triangulator.h"
#include "voxstore/progress.h"
#include "voxstore/status.h"
#include "storage/metacell/metacell_grid.h"

namespace voxstore::query {

// `count` records back to back at `records`.
struct RecordSpan {
  const char* records = nullptr;
  size_t count = 0;
};

inline constexpr int64_t kWorkItemsPerAdd = 8;

struct IsosurfaceOptions {
  bool normals = false;            // emit per-vertex normals (−gradient, normalised)
  int threads = 0;                 // worker threads; 0 = all hardware threads
  int records_per_batch = 64;      // records per work item (at most)
  Progress* progress = nullptr;    // advanced by one per record; Cancelled() stops the extraction
};

struct IsosurfaceStats {
  int64_t metacells = 0;           // records triangulated
  int64_t active_cells = 0;        // cells with vmin < λ <= vmax
  uint64_t triangles = 0;
  uint64_t vertices = 0;
  double seconds = 0;              // wall time of Add() and Finish() together
  double output_seconds = 0;       // the part of it spent inside sink calls
};

template <typename T>
class IsosurfaceExtractor {
 public:
  IsosurfaceExtractor(const MetacellGrid& grid, double iso, const IsosurfaceOptions& options, MeshSink* sink);

  // Triangulates `count` records starting at `records` and streams the new pieces to the sink.
  Status Add(const char* records, size_t count) { return Add(std::span<const RecordSpan>({{records, count}})); }
  // Triangulates the records of every span, in order, as one sequence.
  Status Add(std::span<const RecordSpan> spans);
  // Finishes the sink. Call once, after the last Add(), only when every Add() succeeded.
  Status Finish();

  const IsosurfaceStats& stats() const { return stats_; }
  size_t open_shared_vertices() const { return merger_.open_shared_vertices(); }

 private:
  Status Validate() const;
  std::unique_ptr<MetacellTriangulator<T>> TakeTriangulator();
  void ReturnTriangulator(std::unique_ptr<MetacellTriangulator<T>> triangulator);
  void UpdateStats(double seconds);

  MetacellGrid grid_;
  double iso_;
  IsosurfaceOptions options_;
  MeshSink* sink_;
  MeshMerger merger_;
  // Triangulators between batches, reused so that their buffers are allocated once per thread.
  std::mutex idle_mu_;
  std::vector<std::unique_ptr<MetacellTriangulator<T>>> idle_;
  IsosurfaceStats stats_;
  double finish_seconds_ = 0;  // time in sink_->Finish()
};

// Triangulates all records in one go and finishes the sink; *stats (may be null) gets the figures.
template <typename T>
Status ExtractIsosurface(const char* records, size_t count, const MetacellGrid& grid, double iso,
                         const IsosurfaceOptions& options, MeshSink* sink, IsosurfaceStats* stats) {
  IsosurfaceExtractor<T> extractor(grid, iso, options, sink);
  Status status = extractor.Add(records, count);
  if (status.ok()) status = extractor.Finish();
  if (stats != nullptr) *stats = extractor.stats();
  return status;
}

extern template class IsosurfaceExtractor<uint8_t>;
extern template class IsosurfaceExtractor<uint16_t>;
extern template class IsosurfaceExtractor<int16_t>;
extern template class IsosurfaceExtractor<float>;

}  // namespace voxstore::query
