#include "tools/query_image.h"

namespace voxstore::tools {

namespace po = boost::program_options;

void AddQueryImageOptions(po::options_description* options, QueryImageArgs* args) {
  options->add_options()
      ("image", po::value(&args->image), "also rasterize the isosurface into this image (.png or .exr with Z)")
      ("camera", po::value(&args->camera), "camera JSON file for --image (DESIGN.md)");
}

RasterizingMeshSink::RasterizingMeshSink(const render::Camera& camera, query::MeshSink* next)
    : rasterizer_(camera), next_(next) {}

Status RasterizingMeshSink::AddVertices(std::span<const float> positions, std::span<const float> normals) {
  positions_.insert(positions_.end(), positions.begin(), positions.end());
  return next_ ? next_->AddVertices(positions, normals) : Status::Ok();
}

Status RasterizingMeshSink::AddTriangles(std::span<const uint32_t> indices) {
  VOXSTORE_RETURN_IF_ERROR(rasterizer_.AddTriangles(positions_, indices));
  return next_ ? next_->AddTriangles(indices) : Status::Ok();
}

Status RasterizingMeshSink::Finish() { return next_ ? next_->Finish() : Status::Ok(); }

Result<std::unique_ptr<QueryImage>> QueryImage::Open(FileSystem* fs, const QueryImageArgs& args) {
  if (args.image.empty() != args.camera.empty()) {
    return Status::InvalidArgument("--image and --camera: give both or neither");
  }
  if (args.image.empty()) return std::unique_ptr<QueryImage>();
  VOXSTORE_RETURN_IF_ERROR(render::CheckImagePath(args.image));
  VOXSTORE_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(fs, args.camera));
  VOXSTORE_ASSIGN_OR_RETURN(const render::Camera camera, render::ParseCameraJson(text, args.camera));
  return std::unique_ptr<QueryImage>(new QueryImage(args.image, camera));
}

std::unique_ptr<RasterizingMeshSink> QueryImage::MakeSink(query::MeshSink* next) const {
  return std::make_unique<RasterizingMeshSink>(camera_, next);
}

Status QueryImage::Write(FileSystem* fs, RasterizingMeshSink* sink, Communicator* comm,
                         render::CompositeStats* stats) const {
  if (comm == nullptr || comm->size() == 1) {
    if (stats) *stats = render::CompositeStats{};
    return render::WriteImage(fs, path_, sink->TakeImage());
  }
  Result<render::Image> composite = render::CompositeFrames(*comm, sink->TakeImage(), stats);
  Status written = composite.status();
  if (composite.ok() && comm->rank() == 0) written = render::WriteImage(fs, path_, *composite);
  return AgreeOnStatus(*comm, kQueryImageTag, written);
}

}  // namespace voxstore::tools
