// The image of a query: `voxstore query … --image out.png|out.exr --camera cam.json` rasterizes
// the isosurface's triangles while they stream (render/raster/rasterizer.h) and writes the frame;
// under mpirun every rank rasterizes its own triangles, the frames are composited by binary swap
// (render/composite/binary_swap.h) and rank 0 writes the image. The result equals the image of
// the same query in one process, pixel for pixel.
//
// Use: AddQueryImageOptions on the command's options; QueryImage::Open after parsing (null
// without --image); MakeSink for the query, in front of the mesh sink the query would use anyway;
// after the query, Write on every rank, then GatherImageSeconds for the rasterization and
// compositing times of every rank. QueryImage owns the camera; a sink borrows its `next`.
// Thread safety: one thread at a time per object (a sink is called as MeshSink says).
#pragma once

#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <boost/program_options.hpp>

#include "voxstore/query.h"
#include "render/camera.h"
#include "render/composite/binary_swap.h"
#include "render/image.h"
#include "render/raster/rasterizer.h"
#include "storage/base/communicator.h"
#include "voxstore/status.h"
#include "voxstore/file_system.h"

namespace voxstore::tools {

// Messages of QueryImage::Write's agreement and of GatherImageSeconds (compositing's tag range
// is 200-299).
inline constexpr int kQueryImageTag = 250;
inline constexpr int kQueryImageSecondsTag = 251;      // the gather
inline constexpr int kQueryImageSecondsDoneTag = 252;  // its agreement

struct QueryImageArgs {
  std::string image;   // --image: .png or .exr; empty: no image
  std::string camera;  // --camera: camera JSON file (DESIGN.md)
};

// Adds --image and --camera to `options`, bound to `args`.
void AddQueryImageOptions(boost::program_options::options_description* options, QueryImageArgs* args);

// A MeshSink that rasterizes the triangles as they arrive and passes every piece on to `next`
// (when not null). It keeps the vertex positions (12 bytes a vertex), since a triangle may name
// any vertex appended before it.
class RasterizingMeshSink final : public MeshSink {
 public:
  RasterizingMeshSink(const Camera& camera, MeshSink* next);

  Status AddVertices(std::span<const float> positions, std::span<const float> normals) override;
  Status AddTriangles(std::span<const uint32_t> indices) override;
  Status Finish() override;

  const render::Rasterizer& rasterizer() const { return rasterizer_; }
  Image TakeImage() { return rasterizer_.TakeImage(); }
  // Wall time spent drawing triangles so far (part of the query's output time).
  double rasterization_seconds() const { return rasterization_seconds_; }

 private:
  render::Rasterizer rasterizer_;
  MeshSink* next_;
  std::vector<float> positions_;
  double rasterization_seconds_ = 0;
};

// One rank's image times: `query --stats/--json` report them as "rasterization" and "compositing".
struct ImageSeconds {
  double rasterization = 0;  // RasterizingMeshSink::rasterization_seconds()
  double compositing = 0;    // CompositeStats::seconds of QueryImage::Write (0 in one process)
};

// Rank 0 gets every rank's `mine`, by rank; the other ranks get an empty vector. Every rank returns
// the same Status.
Result<std::vector<ImageSeconds>> GatherImageSeconds(Communicator& comm, const ImageSeconds& mine);

class QueryImage {
 public:
  // Null without --image. Errors: --image without --camera (or the reverse), an image path that
  // is not .png/.exr, an unreadable or invalid camera file.
  static Result<std::unique_ptr<QueryImage>> Open(FileSystem* fs, const QueryImageArgs& args);

  const Camera& camera() const { return camera_; }
  const std::string& path() const { return path_; }

  // The sink for one query: rasterizes, then forwards to `next` (may be null).
  std::unique_ptr<RasterizingMeshSink> MakeSink(MeshSink* next) const;

  // Call on every rank after the query succeeded. With `comm` (size > 1) the ranks' frames are
  // composited and rank 0 writes the image; without, this process writes it. Every rank returns
  // the same Status. `stats` (may be null) gets the compositing figures.
  Status Write(FileSystem* fs, RasterizingMeshSink* sink, Communicator* comm, render::CompositeStats* stats) const;

 private:
  QueryImage(std::string path, const Camera& camera) : path_(std::move(path)), camera_(camera) {}
  std::string path_;
  Camera camera_;
};

}  // namespace voxstore::tools
