// write_seeds OUT_DIR: the engine's own files from which tests/fuzz/make_corpora.sh takes the seed
// corpora: stores of a 17³ uint8 sphere (plain, zstd chunks, two partitions), a legacy block
// directory (block and spatial index files of b = 4 and 8), the samples of a 9³ uint8 sphere (for
// the volume formats' seeds), a small PLY mesh with and without normals, and a camera. Small on
// purpose: the seeds are committed.
#include <cstdio>
#include <string>
#include <vector>

#include "index/step/partitioned_ingest.h"
#include "query/ply_writer.h"
#include "render/block_source.h"
#include "render/camera.h"
#include "storage/procedural/procedural_source.h"

namespace voxstore {
namespace {

Result<std::unique_ptr<VolumeSource>> Sphere(int64_t n = 17) {
  return MakeProceduralSource(
      ProceduralSpec{.kind = "sphere", .dims = {n, n, n}, .type = ScalarType::kUint8});
}

Status WriteSamples(FileSystem* fs, const std::string& path, int64_t n) {
  VOXSTORE_ASSIGN_OR_RETURN(auto source, Sphere(n));
  std::string samples(static_cast<size_t>(source->info().TotalBytes()), '\0');
  VOXSTORE_RETURN_IF_ERROR(source->ReadSlices(0, n, samples.data()));
  return WriteFileAtomically(fs, path, samples);
}

Status WriteStore(FileSystem* fs, const std::string& dir, Compression compression, int partitions) {
  VOXSTORE_ASSIGN_OR_RETURN(auto source, Sphere());
  const IngestOptions options{.metacell_size = 8, .compression = compression, .threads = 1};
  if (partitions == 1) return index::IngestTimeStep(fs, dir, 0, source.get(), options, NoProgress()).status();
  return index::IngestPartitionedTimeStep(fs, dir, 0, source.get(), options, {.partitions = partitions},
                                          NoProgress())
      .status();
}

// A tetrahedron: four vertices, four triangles.
Status WriteMesh(FileSystem* fs, const std::string& path, bool normals) {
  const std::vector<float> positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  const std::vector<float> unit = {-1, -1, -1, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  const std::vector<uint32_t> triangles = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  VOXSTORE_ASSIGN_OR_RETURN(auto writer, query::PlyWriter::ToFile(fs, path, normals));
  VOXSTORE_RETURN_IF_ERROR(writer->AddVertices(positions, normals ? unit : std::vector<float>{}));
  VOXSTORE_RETURN_IF_ERROR(writer->AddTriangles(triangles));
  return writer->Finish();
}

Status WriteAll(const std::string& out) {
  FileSystem* fs = DefaultFileSystem();
  VOXSTORE_RETURN_IF_ERROR(WriteStore(fs, JoinPath(out, "store"), Compression::kNone, 1));
  VOXSTORE_RETURN_IF_ERROR(WriteStore(fs, JoinPath(out, "store_zstd"), Compression::kZstd, 1));
  VOXSTORE_RETURN_IF_ERROR(WriteStore(fs, JoinPath(out, "store_parts"), Compression::kNone, 2));
  VOXSTORE_ASSIGN_OR_RETURN(auto source, Sphere());
  const int sizes[] = {4, 8};
  VOXSTORE_RETURN_IF_ERROR(
      render::BuildBlockDirectory(fs, JoinPath(out, "blocks"), source.get(), sizes, NoProgress()));
  VOXSTORE_RETURN_IF_ERROR(WriteSamples(fs, JoinPath(out, "sphere_9x9x9_uint8.raw"), 9));
  VOXSTORE_RETURN_IF_ERROR(WriteMesh(fs, JoinPath(out, "mesh.ply"), false));
  VOXSTORE_RETURN_IF_ERROR(WriteMesh(fs, JoinPath(out, "mesh_normals.ply"), true));
  const Camera camera{
      .eye = {40, -30, 25}, .center = {8, 8, 8}, .up = {0, 0, 1}, .width = 64, .height = 48};
  return WriteFileAtomically(fs, JoinPath(out, "camera.json"), CameraToJson(camera));
}

}  // namespace
}  // namespace voxstore

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: write_seeds OUT_DIR\n");
    return 2;
  }
  const voxstore::Status status = voxstore::WriteAll(argv[1]);
  if (!status.ok()) std::fprintf(stderr, "write_seeds: %s\n", status.message().c_str());
  return status.ok() ? 0 : 1;
}
