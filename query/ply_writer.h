// PlyWriter: a MeshSink that writes the mesh as binary little-endian PLY (DESIGN.md, mesh output):
//   element vertex N: float x, y, z (voxel space) [+ float nx, ny, nz when written with normals]
//   element face M:   list uchar int vertex_indices (always 3 indices)
//
// The header needs N and M, which are known only at the end, and the mesh may be larger than
// memory, so vertices and faces are streamed to two spool files and Finish() assembles header +
// vertices + faces. To a file `path` (ToFile) the spools are `path.vertices.tmp` and
// `path.faces.tmp` beside it, the assembly goes to `path.tmp`, which is synced and renamed to
// `path` (then the directory is synced): a failed or abandoned extraction never leaves a partial
// mesh under `path`. To a stream (ToStream, for `--out -`) the spools live in a given directory
// and Finish() copies the assembled file to the stream. All file access goes through FileSystem.
// Memory: one write buffer per spool (kSpoolBufferBytes) and one copy buffer.
// Ownership: the writer borrows `fs` and `out`; both must outlive it. The destructor removes every
// temporary file it created, so a writer destroyed without a successful Finish() leaves nothing.
// Thread safety: one thread at a time (the MeshSink contract). Two writers must not target the
// same path at once.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <memory>
#include <span>
#include <string>

#include "voxstore/query.h"
#include "voxstore/status.h"
#include "voxstore/file_system.h"

namespace voxstore::query {

class PlyWriter final : public MeshSink {
 public:
  static constexpr size_t kSpoolBufferBytes = size_t{1} << 20;
  // PLY's `int` vertex indices address at most this many vertices.
  static constexpr uint64_t kMaxVertices = 2147483647;

  // A writer that publishes the mesh as `path` on `fs` when Finish() succeeds.
  static Result<std::unique_ptr<PlyWriter>> ToFile(FileSystem* fs, const std::string& path, bool normals);
  // A writer that writes the mesh to *out in Finish(), spooling in directory `spool_dir` of `fs`.
  static Result<std::unique_ptr<PlyWriter>> ToStream(FileSystem* fs, const std::string& spool_dir,
                                                     std::ostream* out, bool normals);
  ~PlyWriter() override;
  PlyWriter(const PlyWriter&) = delete;
  PlyWriter& operator=(const PlyWriter&) = delete;

  // `normals` must be non-empty exactly when the writer was created with normals.
  Status AddVertices(std::span<const float> positions, std::span<const float> normals) override;
  Status AddTriangles(std::span<const uint32_t> indices) override;
  Status Finish() override;

  uint64_t vertices() const { return vertices_; }
  uint64_t triangles() const { return triangles_; }

 private:
  class Spool;
  PlyWriter(FileSystem* fs, std::string name, std::string path, std::ostream* out, bool normals);
  Status Open(const std::string& spool_prefix);
  Status Assemble();
  Status CopySpool(const Spool& spool, WritableFile* file);
  std::string Header() const;
  void RemoveTemporaries();

  FileSystem* fs_;
  std::string name_;          // the target as messages name it ("mesh.ply", "<stdout>")
  std::string path_;          // final path (file target), empty for a stream
  std::ostream* out_;         // stream target, nullptr for a file
  bool normals_;
  std::unique_ptr<Spool> vertex_spool_, face_spool_;
  bool assembly_created_ = false;
  bool finished_ = false;
  Status failure_;            // the first failure; later calls return it
  uint64_t vertices_ = 0, triangles_ = 0;
};

}  // namespace voxstore::query
