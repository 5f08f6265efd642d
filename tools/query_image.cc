#include "tools/query_image.h"

#include <chrono>
#include <cstring>

namespace voxstore::tools {

namespace po = boost::program_options;

void AddQueryImageOptions(po::options_description* options, QueryImageArgs* args) {
  options->add_options()
      ("image", po::value(&args->image), "also rasterize the isosurface into this image (.png or .exr with Z)")
      ("camera", po::value(&args->camera), "camera JSON file for --image (DESIGN.md)");
}

RasterizingMeshSink::RasterizingMeshSink(const Camera& camera, MeshSink* next)
    : rasterizer_(camera), next_(next) {}

Status RasterizingMeshSink::AddVertices(std::span<const float> positions, std::span<const float> normals) {
  positions_.insert(positions_.end(), positions.begin(), positions.end());
  return next_ ? next_->AddVertices(positions, normals) : Status::Ok();
}

Status RasterizingMeshSink::AddTriangles(std::span<const uint32_t> indices) {
  const auto start = std::chrono::steady_clock::now();
  const Status drawn = rasterizer_.AddTriangles(positions_, indices);
  rasterization_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  VOXSTORE_RETURN_IF_ERROR(drawn);
  return next_ ? next_->AddTriangles(indices) : Status::Ok();
}

Status RasterizingMeshSink::Finish() { return next_ ? next_->Finish() : Status::Ok(); }

Result<std::unique_ptr<QueryImage>> QueryImage::Open(FileSystem* fs, const QueryImageArgs& args) {
  if (args.image.empty() != args.camera.empty()) {
    return Status::InvalidArgument("--image and --camera: give both or neither");
  }
  if (args.image.empty()) return std::unique_ptr<QueryImage>();
  VOXSTORE_RETURN_IF_ERROR(CheckImagePath(args.image));
  VOXSTORE_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(fs, args.camera));
  VOXSTORE_ASSIGN_OR_RETURN(const Camera camera, ParseCameraJson(text, args.camera));
  return std::unique_ptr<QueryImage>(new QueryImage(args.image, camera));
}

std::unique_ptr<RasterizingMeshSink> QueryImage::MakeSink(MeshSink* next) const {
  return std::make_unique<RasterizingMeshSink>(camera_, next);
}

Status QueryImage::Write(FileSystem* fs, RasterizingMeshSink* sink, Communicator* comm,
                         render::CompositeStats* stats) const {
  if (comm == nullptr || comm->size() == 1) {
    if (stats) *stats = render::CompositeStats{};
    return WriteImage(fs, path_, sink->TakeImage());
  }
  Result<Image> composite = render::CompositeFrames(*comm, sink->TakeImage(), stats);
  Status written = composite.status();
  if (composite.ok() && comm->rank() == 0) written = WriteImage(fs, path_, *composite);
  return AgreeOnStatus(*comm, kQueryImageTag, written);
}

Result<std::vector<ImageSeconds>> GatherImageSeconds(Communicator& comm, const ImageSeconds& mine) {
  auto gathered = GatherToRoot(comm, kQueryImageSecondsTag, std::as_bytes(std::span(&mine, 1)));
  std::vector<ImageSeconds> seconds;
  Status decoded = gathered.status();
  for (size_t k = 0; gathered.ok() && k < gathered->size(); ++k) {
    const std::vector<std::byte>& bytes = (*gathered)[k];
    if (bytes.size() != sizeof(ImageSeconds)) {
      decoded = Status::Corruption("image seconds of rank " + std::to_string(k) + ": " +
                                   std::to_string(bytes.size()) + " bytes, expected " +
                                   std::to_string(sizeof(ImageSeconds)));
      break;
    }
    std::memcpy(&seconds.emplace_back(), bytes.data(), sizeof(ImageSeconds));
  }
  VOXSTORE_RETURN_IF_ERROR(AgreeOnStatus(comm, kQueryImageSecondsDoneTag, decoded));
  return seconds;
}

}  // namespace voxstore::tools
