// SpooledMeshWriter: what the mesh file writers (PLY, STL, OBJ, glb) share. A mesh may be larger
// than memory, and every format needs something only the end knows before its data (PLY's and
// glb's counts, glb's bounds, STL's triangle count and each triangle's coordinates), so vertices and
// triangles are streamed to two spool files and Finish() calls the format's Assemble(), which reads
// the spools back and writes the file front to back through Write().
//
// To a file `path` (a writer made with a path) the spools are `path.vertices.tmp` and
// `path.faces.tmp` beside it and the assembly goes to `path.tmp`, which is synced and renamed to
// `path` (then the directory is synced): a failed or abandoned extraction never leaves a partial
// mesh under `path`. To a stream the spools live in a given directory and the assembly is written
// to the stream. All file access goes through FileSystem.
// Spools: vertices as little-endian float x, y, z [+ nx, ny, nz], triangles as three little-endian
// uint32 vertex indices. Memory: one buffer per spool, one read and one output buffer
// (kSpoolBufferBytes each), plus what a format's Assemble() documents.
// Ownership: the writer borrows `fs` and `out`; both must outlive it. The destructor removes every
// temporary file it created, so a writer destroyed without a successful Finish() leaves nothing.
// Thread safety: one thread at a time (the MeshSink contract). Two writers must not target the
// same path at once.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <memory>
#include <span>
#include <string>

#include "voxstore/query.h"
#include "voxstore/file_system.h"
#include "voxstore/status.h"

namespace voxstore::query {

class SpooledMeshWriter : public MeshSink {
 public:
  static constexpr size_t kSpoolBufferBytes = size_t{1} << 20;

  ~SpooledMeshWriter() override;
  SpooledMeshWriter(const SpooledMeshWriter&) = delete;
  SpooledMeshWriter& operator=(const SpooledMeshWriter&) = delete;

  // `normals` must be non-empty exactly when the writer was created with normals.
  Status AddVertices(std::span<const float> positions, std::span<const float> normals) final;
  Status AddTriangles(std::span<const uint32_t> indices) final;
  Status Finish() final;

  uint64_t vertices() const { return vertices_; }
  uint64_t triangles() const { return triangles_; }

 protected:
  // Where a writer's file goes: `path` on `fs` (out == nullptr), or `out` with the spools in
  // `spool_dir`. `format` names the format in messages; `max_vertices` is what its indices address.
  struct Target {
    FileSystem* fs = nullptr;
    std::string path;
    std::ostream* out = nullptr;
    std::string spool_dir;
  };
  SpooledMeshWriter(const Target& target, bool normals, const char* format, uint64_t max_vertices);
  // Creates the spools; a factory calls it before handing the writer out.
  Status Open();

  bool normals() const { return normals_; }
  size_t vertex_record_bytes() const { return normals_ ? 24 : 12; }
  // Componentwise bounds of the positions added (meaningful when vertices() > 0).
  const std::array<float, 3>& lower() const { return lower_; }
  const std::array<float, 3>& upper() const { return upper_; }
  FileSystem* fs() const { return fs_; }
  const std::string& vertex_spool_path() const;

  // Writes the whole file: Write() in file order, reading the spools with ReadVertices(),
  // ReadTriangles() or (random access) through vertex_spool_path(). Called once, spools closed.
  virtual Status Assemble() = 0;
  Status Write(const void* data, size_t n);
  // Calls `batch(records, count)` over the spooled vertex records (or triangles: 3 uint32 each) in
  // order, at most kSpoolBufferBytes at a time.
  using Batch = std::function<Status(const char* records, size_t count)>;
  Status ReadVertices(const Batch& batch);
  Status ReadTriangles(const Batch& batch);

 private:
  class Spool;
  Status ReadSpool(const Spool& spool, size_t record_bytes, const Batch& batch);
  Status AssembleAndPublish();
  Status Flush();
  void RemoveTemporaries();

  FileSystem* fs_;
  std::string name_;          // the target as messages name it ("mesh.ply", "<stdout>")
  std::string path_;          // final path (file target), empty for a stream
  std::ostream* out_;         // stream target, nullptr for a file
  std::string spool_prefix_;
  bool normals_;
  const char* format_;
  uint64_t max_vertices_;
  std::unique_ptr<Spool> vertex_spool_, face_spool_;
  std::unique_ptr<WritableFile> assembly_;
  std::string output_buffer_;  // Write()'s pending bytes
  bool assembly_created_ = false;
  bool finished_ = false;
  Status failure_;            // the first failure; later calls return it
  uint64_t vertices_ = 0, triangles_ = 0;
  std::array<float, 3> lower_{}, upper_{};
};

}  // namespace voxstore::query
