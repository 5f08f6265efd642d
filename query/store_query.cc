// The isosurface queries of the public API (voxstore/query.h) over a Store's Step: each partition's
// tree and bricks through RunIsosurfaceQuery (query/isosurface_query.h).
#include <cmath>
#include <string>

#include "index/store/store_step.h"
#include "query/isosurface_query.h"
#include "voxstore/query.h"

namespace voxstore {
namespace {

// Passes one partition's mesh on to the caller's sink with its vertex numbers shifted past those of
// the partitions before it, and keeps Finish() for the last partition's.
class PartitionSink final : public MeshSink {
 public:
  PartitionSink(MeshSink* out, uint64_t first_vertex, bool last) : out_(out), first_vertex_(first_vertex), last_(last) {}

  Status AddVertices(std::span<const float> positions, std::span<const float> normals) override {
    return out_->AddVertices(positions, normals);
  }
  Status AddTriangles(std::span<const uint32_t> indices) override {
    shifted_.resize(indices.size());
    for (size_t i = 0; i < indices.size(); ++i) shifted_[i] = static_cast<uint32_t>(indices[i] + first_vertex_);
    return out_->AddTriangles(shifted_);
  }
  Status Finish() override { return last_ ? out_->Finish() : Status::Ok(); }

 private:
  MeshSink* out_;
  uint64_t first_vertex_;
  bool last_;
  std::vector<uint32_t> shifted_;
};

void Accumulate(const QueryStats& part, QueryStats* total) {
  total->active_metacells += part.active_metacells;
  total->ranges += part.ranges;
  total->bytes_read += part.bytes_read;
  total->active_bytes += part.active_bytes;
  total->requests += part.requests;
  total->triangles += part.triangles;
  total->vertices += part.vertices;
  total->active_cells += part.active_cells;
  total->retrieval_seconds += part.retrieval_seconds;
  total->triangulation_seconds += part.triangulation_seconds;
  total->output_seconds += part.output_seconds;
  total->total_seconds += part.total_seconds;
}

}  // namespace

Status QueryIsosurface(const Step& step, double iso, const QueryOptions& options, MeshSink* sink, QueryStats* stats) {
  const index::StoreStep& store_step = index::AsStoreStep(step);
  QueryStats total;
  for (int r = 0; r < store_step.partitions(); ++r) {
    VOXSTORE_ASSIGN_OR_RETURN(const index::TimeStep* partition, store_step.Partition(r));
    PartitionSink part_sink(sink, total.vertices, r + 1 == store_step.partitions());
    QueryStats part;
    VOXSTORE_RETURN_IF_ERROR(query::RunIsosurfaceQuery(*partition, iso, options, &part_sink, &part));
    Accumulate(part, &total);
  }
  if (stats != nullptr) *stats = total;
  return Status::Ok();
}

}  // namespace voxstore
