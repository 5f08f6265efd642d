#include "query/ply_writer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <random>
#include <sstream>

#include "query/isosurface.h"
#include "query/ply_reader.h"
#include "tests/query/test_volumes.h"
#include "tests/support/test_support.h"

namespace voxstore::query {
namespace {

// A FileSystem over another that fails the nth Append (counting from construction; 0: none) and,
// when asked, every rename.
class FailingFileSystem final : public FileSystem {
 public:
  FailingFileSystem(FileSystem* base, int fail_append, bool fail_renames)
      : base_(base), fail_append_(fail_append), fail_renames_(fail_renames) {}

  Result<std::unique_ptr<ReadableFile>> NewReadableFile(const std::string& path,
                                                        const FileOptions& o) override {
    return base_->NewReadableFile(path, o);
  }
  Result<std::unique_ptr<WritableFile>> NewWritableFile(const std::string& path,
                                                        const FileOptions& o) override {
    VOXSTORE_ASSIGN_OR_RETURN(auto file, base_->NewWritableFile(path, o));
    return std::unique_ptr<WritableFile>(new Writable(this, std::move(file)));
  }
  bool FileExists(const std::string& path) override { return base_->FileExists(path); }
  bool IsDirectory(const std::string& path) override { return base_->IsDirectory(path); }
  Result<uint64_t> GetFileSize(const std::string& path) override { return base_->GetFileSize(path); }
  Status RenameFile(const std::string& from, const std::string& to) override {
    return fail_renames_ ? Status::IOError(to + ": rename refused") : base_->RenameFile(from, to);
  }
  Status RemoveFile(const std::string& path) override { return base_->RemoveFile(path); }
  Status CreateDirs(const std::string& path) override { return base_->CreateDirs(path); }
  Status RemoveDir(const std::string& path) override { return base_->RemoveDir(path); }
  Result<std::vector<std::string>> ListDir(const std::string& path) override { return base_->ListDir(path); }
  Status SyncDir(const std::string& path) override { return base_->SyncDir(path); }
  Result<bool> CreateNewDir(const std::string& path) override { return base_->CreateNewDir(path); }
  Result<std::unique_ptr<FileLock>> LockFile(const std::string& path) override { return base_->LockFile(path); }
  Result<std::unique_ptr<FileLock>> TryLockFile(const std::string& path) override {
    return base_->TryLockFile(path);
  }
  int appends() const { return appends_; }

 private:
  class Writable final : public WritableFile {
   public:
    Writable(FailingFileSystem* fs, std::unique_ptr<WritableFile> base) : fs_(fs), base_(std::move(base)) {}
    Status Append(const void* data, size_t n) override {
      if (++fs_->appends_ == fs_->fail_append_) return Status::IOError("disk full");
      return base_->Append(data, n);
    }
    Status Sync() override { return base_->Sync(); }
    Status Close() override { return base_->Close(); }
    uint64_t Size() const override { return base_->Size(); }

   private:
    FailingFileSystem* fs_;
    std::unique_ptr<WritableFile> base_;
  };
  FileSystem* base_;
  int fail_append_, appends_ = 0;
  bool fail_renames_;
};

Mesh RandomMesh(size_t vertices, size_t triangles, bool normals, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> coord(-5, 300);
  Mesh mesh;
  for (size_t i = 0; i < 3 * vertices; ++i) mesh.positions.push_back(coord(rng));
  if (normals) {
    for (size_t i = 0; i < 3 * vertices; ++i) mesh.normals.push_back(coord(rng) / 300);
  }
  std::uniform_int_distribution<uint32_t> index(0, static_cast<uint32_t>(vertices - 1));
  for (size_t i = 0; i < 3 * triangles; ++i) mesh.triangles.push_back(index(rng));
  return mesh;
}

// Appends the mesh in a few pieces: all vertices first, then the triangles.
Status WriteMesh(const Mesh& mesh, MeshSink* sink) {
  const size_t n = mesh.positions.size(), half = n / 6 * 3;
  std::span<const float> p(mesh.positions), nn(mesh.normals);
  VOXSTORE_RETURN_IF_ERROR(sink->AddVertices(p.first(half), mesh.has_normals() ? nn.first(half) : nn));
  VOXSTORE_RETURN_IF_ERROR(sink->AddVertices(p.subspan(half), mesh.has_normals() ? nn.subspan(half) : nn));
  const size_t t = mesh.triangles.size() / 6 * 3;
  std::span<const uint32_t> tri(mesh.triangles);
  VOXSTORE_RETURN_IF_ERROR(sink->AddTriangles(tri.first(t)));
  VOXSTORE_RETURN_IF_ERROR(sink->AddTriangles(tri.subspan(t)));
  return sink->Finish();
}

void ExpectSameArrays(const Mesh& expected, const Mesh& actual) {
  EXPECT_EQ(expected.positions, actual.positions);
  EXPECT_EQ(expected.normals, actual.normals);
  EXPECT_EQ(expected.triangles, actual.triangles);
}

TEST(PlyWriterTest, RoundTripsThroughTheReaderAndLeavesOnlyTheMesh) {
  for (bool normals : {false, true}) {
    auto fs = NewMemoryFileSystem();
    ASSERT_TRUE(fs->CreateDirs("out").ok());
    // More than one spool buffer of vertices and faces.
    const Mesh mesh = RandomMesh(120000, 90000, normals, 1);
    auto writer = PlyWriter::ToFile(fs.get(), "out/mesh.ply", normals);
    ASSERT_TRUE(writer.ok()) << writer.status().message();
    ASSERT_TRUE(WriteMesh(mesh, writer->get()).ok());
    EXPECT_EQ((*writer)->vertices(), mesh.vertex_count());
    EXPECT_EQ((*writer)->triangles(), mesh.triangle_count());
    writer->reset();
    auto read = ReadPly(fs.get(), "out/mesh.ply");
    ASSERT_TRUE(read.ok()) << read.status().message();
    ExpectSameArrays(mesh, *read);
    EXPECT_EQ(fs->ListDir("out").value(), std::vector<std::string>{"mesh.ply"});
  }
}

TEST(PlyWriterTest, WritesTheDesignHeader) {
  auto fs = NewMemoryFileSystem();
  auto writer = PlyWriter::ToFile(fs.get(), "m.ply", true);
  ASSERT_TRUE(writer.ok());
  ASSERT_TRUE(WriteMesh(RandomMesh(5, 2, true, 2), writer->get()).ok());
  const std::string bytes = ReadFileToString(fs.get(), "m.ply").value();
  const std::string header =
      "ply\nformat binary_little_endian 1.0\ncomment voxstore isosurface\nelement vertex 5\n"
      "property float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\n"
      "property float nz\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n";
  ASSERT_EQ(bytes.substr(0, header.size()), header);
  EXPECT_EQ(bytes.size(), header.size() + 5 * 24 + 2 * 13);
  EXPECT_EQ(bytes[header.size() + 5 * 24], 3);  // first face: 3 indices
}

TEST(PlyWriterTest, WritesToAStreamAndRemovesItsSpools) {
  auto fs = NewMemoryFileSystem();
  ASSERT_TRUE(fs->CreateDirs("tmp").ok());
  std::ostringstream out;
  const Mesh mesh = RandomMesh(3000, 5000, false, 3);
  auto writer = PlyWriter::ToStream(fs.get(), "tmp", &out, false);
  ASSERT_TRUE(writer.ok());
  ASSERT_TRUE(WriteMesh(mesh, writer->get()).ok());
  writer->reset();
  auto read = ParsePly(out.str(), "<stdout>");
  ASSERT_TRUE(read.ok()) << read.status().message();
  ExpectSameArrays(mesh, *read);
  EXPECT_TRUE(fs->ListDir("tmp")->empty());
}

// One Add of more records than a spool buffer holds (1 MiB: 43690 vertices with normals, 80659
// triangles) is encoded in several pieces; the file is the same as from many small Adds.
TEST(PlyWriterTest, AddsLargerThanTheSpoolBufferRoundTrip) {
  auto fs = NewMemoryFileSystem();
  ASSERT_TRUE(fs->CreateDirs("tmp").ok());
  const Mesh mesh = RandomMesh(100003, 200001, true, 4);
  std::ostringstream whole, pieces;
  auto writer = PlyWriter::ToStream(fs.get(), "tmp", &whole, true);
  ASSERT_TRUE(writer.ok());
  ASSERT_TRUE(WriteMesh(mesh, writer->get()).ok());
  auto read = ParsePly(whole.str(), "<stdout>");
  ASSERT_TRUE(read.ok()) << read.status().message();
  ExpectSameArrays(mesh, *read);
  auto small = PlyWriter::ToStream(fs.get(), "tmp", &pieces, true);
  ASSERT_TRUE(small.ok());
  for (size_t v = 0; v < mesh.vertex_count(); v += 1000) {
    const size_t n = 3 * std::min<size_t>(1000, mesh.vertex_count() - v);
    ASSERT_TRUE((*small)
                    ->AddVertices(std::span<const float>(mesh.positions).subspan(3 * v, n),
                                  std::span<const float>(mesh.normals).subspan(3 * v, n))
                    .ok());
  }
  for (size_t t = 0; t < mesh.triangles.size(); t += 3000) {
    const size_t n = std::min<size_t>(3000, mesh.triangles.size() - t);
    ASSERT_TRUE((*small)->AddTriangles(std::span<const uint32_t>(mesh.triangles).subspan(t, n)).ok());
  }
  ASSERT_TRUE((*small)->Finish().ok());
  EXPECT_EQ(whole.str(), pieces.str());
}

TEST(PlyWriterTest, WritesRealFiles) {
  voxstore::testing::ScratchDir dir;
  const Mesh mesh = RandomMesh(1000, 1500, true, 4);
  const std::string path = dir.File("mesh.ply");
  auto writer = PlyWriter::ToFile(DefaultFileSystem(), path, true);
  ASSERT_TRUE(writer.ok()) << writer.status().message();
  ASSERT_TRUE(WriteMesh(mesh, writer->get()).ok());
  writer->reset();
  auto read = ReadPly(DefaultFileSystem(), path);
  ASSERT_TRUE(read.ok()) << read.status().message();
  ExpectSameArrays(mesh, *read);
  EXPECT_EQ(DefaultFileSystem()->ListDir(dir.path()).value(), std::vector<std::string>{"mesh.ply"});
}

TEST(PlyWriterTest, AbandonedWriterLeavesNothing) {
  auto fs = NewMemoryFileSystem();
  ASSERT_TRUE(fs->CreateDirs("out").ok());
  const Mesh mesh = RandomMesh(100, 100, false, 5);
  {
    auto writer = PlyWriter::ToFile(fs.get(), "out/mesh.ply", false);
    ASSERT_TRUE(writer.ok());
    ASSERT_TRUE((*writer)->AddVertices(mesh.positions, {}).ok());
  }
  EXPECT_TRUE(fs->ListDir("out")->empty());
}

// Every failure (a spool write, the assembly, the rename) leaves the previous mesh untouched and
// no temporary file behind.
TEST(PlyWriterTest, FailureKeepsThePreviousMeshAndLeavesNoTemporaries) {
  const Mesh old_mesh = RandomMesh(10, 10, false, 6);
  const Mesh mesh = RandomMesh(200000, 200000, false, 7);  // the spools flush several times
  auto count_appends = [&] {
    auto memory = NewMemoryFileSystem();
    FailingFileSystem fs(memory.get(), 0, false);
    auto writer = PlyWriter::ToFile(&fs, "mesh.ply", false);
    EXPECT_TRUE(WriteMesh(mesh, writer->get()).ok());
    return fs.appends();
  };
  const int appends = count_appends();
  ASSERT_GT(appends, 6);
  for (int fail_append = 0; fail_append <= appends; ++fail_append) {
    const bool fail_renames = fail_append == 0;
    SCOPED_TRACE(fail_renames ? std::string("rename fails")
                              : "append " + std::to_string(fail_append) + " fails");
    auto memory = NewMemoryFileSystem();
    ASSERT_TRUE(memory->CreateDirs("out").ok());
    {
      auto writer = PlyWriter::ToFile(memory.get(), "out/mesh.ply", false);
      ASSERT_TRUE(WriteMesh(old_mesh, writer->get()).ok());
    }
    const std::string old_bytes = ReadFileToString(memory.get(), "out/mesh.ply").value();
    FailingFileSystem fs(memory.get(), fail_append, fail_renames);
    {
      auto writer = PlyWriter::ToFile(&fs, "out/mesh.ply", false);
      ASSERT_TRUE(writer.ok());
      const Status s = WriteMesh(mesh, writer->get());
      ASSERT_FALSE(s.ok());
      EXPECT_EQ(s.message().rfind("out/mesh.ply: ", 0), 0u) << s.message();
    }
    EXPECT_EQ(ReadFileToString(memory.get(), "out/mesh.ply").value(), old_bytes);
    EXPECT_EQ(memory->ListDir("out").value(), std::vector<std::string>{"mesh.ply"});
  }
}

TEST(PlyWriterTest, FailedExtractionPublishesNoMesh) {
  const Dims dims = {40, 40, 40};
  const auto records = testing::EncodeRecords(testing::SphereVolume(dims, {20, 20, 20}, 15), 4);
  auto memory = NewMemoryFileSystem();
  ASSERT_TRUE(memory->CreateDirs("out").ok());
  FailingFileSystem fs(memory.get(), 1, false);
  auto writer = PlyWriter::ToFile(&fs, "out/sphere.ply", false);
  ASSERT_TRUE(writer.ok());
  IsosurfaceOptions options;
  options.records_per_batch = 1;
  const Status s = ExtractIsosurface<float>(records.bytes.data(), records.count, MetacellGrid(dims, 4), 0.0,
                                            options, writer->get(), nullptr);
  EXPECT_EQ(s.message(), "out/sphere.ply: disk full");
  writer->reset();
  EXPECT_TRUE(memory->ListDir("out")->empty());
}

TEST(PlyWriterTest, RejectsMismatchedNormalsAndUnknownVertices) {
  auto fs = NewMemoryFileSystem();
  auto writer = PlyWriter::ToFile(fs.get(), "m.ply", true);
  ASSERT_TRUE(writer.ok());
  const std::vector<float> xyz = {0, 0, 0, 1, 1, 1};
  EXPECT_EQ((*writer)->AddVertices(xyz, {}).code(), Status::Code::kInvalidArgument);
  ASSERT_TRUE((*writer)->AddVertices(xyz, xyz).ok());
  const std::vector<uint32_t> bad = {0, 1, 2};
  EXPECT_EQ((*writer)->AddTriangles(bad).message(), "m.ply: triangle names vertex 2; only 2 vertices added");
}

}  // namespace
}  // namespace voxstore::query
