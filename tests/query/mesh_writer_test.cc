// The STL, OBJ and glb writers on a two-triangle mesh whose bytes are worked out by hand from the
// formats' specifications, and the behaviour all mesh file writers share (query/mesh_writer.h).
// Whole meshes of real queries are read back by independent readers in tests/tools/mesh_formats_test.py.
#include "query/mesh_writer.h"

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "query/stl_writer.h"
#include "tests/support/test_support.h"

namespace voxstore::query {
namespace {

// A unit square in the z = 2 plane, split along its diagonal: vertices 0..3, triangles 012, 023.
const std::vector<float> kPositions = {0, 0, 2, 1, 0, 2, 1, 1, 2, 0, 1, 2};
const std::vector<float> kNormals = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
const std::vector<uint32_t> kTriangles = {0, 1, 2, 0, 2, 3};

std::string Write(FileSystem* fs, const std::string& path, bool normals) {
  auto writer = OpenMeshWriter(fs, path, normals);
  EXPECT_TRUE(writer.ok()) << writer.status().message();
  EXPECT_TRUE((*writer)->AddVertices(kPositions, normals ? kNormals : std::vector<float>{}).ok());
  EXPECT_TRUE((*writer)->AddTriangles(kTriangles).ok());
  const Status s = (*writer)->Finish();
  EXPECT_TRUE(s.ok()) << s.message();
  auto bytes = ReadFileToString(fs, path);
  EXPECT_TRUE(bytes.ok()) << bytes.status().message();
  return bytes.ok() ? *bytes : "";
}

template <typename T>
T Load(const std::string& bytes, size_t at) {
  T v;
  std::memcpy(&v, bytes.data() + at, sizeof v);
  return v;
}

TEST(MeshWriterTest, PicksTheFormatByExtension) {
  EXPECT_EQ(MeshFormatOf("a/mesh.stl"), "stl");
  EXPECT_EQ(MeshFormatOf("mesh.OBJ"), "obj");
  EXPECT_EQ(MeshFormatOf("mesh.glb"), "glb");
  EXPECT_EQ(MeshFormatOf("mesh.ply"), "ply");
  EXPECT_EQ(MeshFormatOf("mesh"), "ply");
  EXPECT_EQ(MeshFormatOf("dir.stl/mesh"), "ply");
  EXPECT_EQ(MeshFormatOf("mesh.glb.0.piece.tmp"), "ply");
}

TEST(MeshWriterTest, StlHoldsEachTrianglesCoordinatesAndFacetNormal) {
  auto fs = NewMemoryFileSystem();
  const std::string stl = Write(fs.get(), "m.stl", false);
  ASSERT_EQ(stl.size(), 84u + 2 * 50);
  EXPECT_NE(stl.rfind("solid", 0), 0u);
  EXPECT_EQ(Load<uint32_t>(stl, 80), 2u);
  for (int t = 0; t < 2; ++t) {
    const size_t record = 84 + 50 * t;
    for (int k = 0; k < 3; ++k) EXPECT_EQ(Load<float>(stl, record + 4 * k), k == 2 ? 1.f : 0.f);
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(Load<float>(stl, record + 12 + 12 * j + 4 * k), kPositions[3 * kTriangles[3 * t + j] + k]);
      }
    }
    EXPECT_EQ(Load<uint16_t>(stl, record + 48), 0);
  }
}

// More vertices than the STL writer's page cache holds, named by triangles all over the mesh.
TEST(MeshWriterTest, StlLooksUpVerticesBeyondItsPageCache) {
  const uint32_t n = static_cast<uint32_t>(3 * StlWriter::kCachePages * StlWriter::kPageVertices + 7);
  std::vector<float> positions(3 * size_t{n});
  for (size_t i = 0; i < positions.size(); ++i) positions[i] = static_cast<float>(i);
  std::vector<uint32_t> triangles;
  for (uint32_t t = 0; t < 20000; ++t) {
    for (uint64_t prime : {7919u, 104729u, 1299709u}) triangles.push_back(static_cast<uint32_t>(t * prime % n));
  }
  auto fs = NewMemoryFileSystem();
  auto writer = OpenMeshWriter(fs.get(), "big.stl", false);
  ASSERT_TRUE(writer.ok()) << writer.status().message();
  ASSERT_TRUE((*writer)->AddVertices(positions, {}).ok());
  ASSERT_TRUE((*writer)->AddTriangles(triangles).ok());
  ASSERT_TRUE((*writer)->Finish().ok());
  const std::string stl = ReadFileToString(fs.get(), "big.stl").value();
  ASSERT_EQ(stl.size(), 84 + 50 * (triangles.size() / 3));
  for (size_t i = 0; i < triangles.size(); ++i) {
    const size_t at = 84 + 50 * (i / 3) + 12 + 12 * (i % 3);
    for (int k = 0; k < 3; ++k) ASSERT_EQ(Load<float>(stl, at + 4 * k), positions[3 * size_t{triangles[i]} + k]) << i;
  }
}

TEST(MeshWriterTest, ObjListsVerticesThenOneBasedFaces) {
  auto fs = NewMemoryFileSystem();
  EXPECT_EQ(Write(fs.get(), "m.obj", false),
            "# voxstore isosurface\n"
            "v 0 0 2\nv 1 0 2\nv 1 1 2\nv 0 1 2\n"
            "f 1 2 3\nf 1 3 4\n");
  EXPECT_EQ(Write(fs.get(), "n.obj", true),
            "# voxstore isosurface\n"
            "v 0 0 2\nv 1 0 2\nv 1 1 2\nv 0 1 2\n"
            "vn 0 0 1\nvn 0 0 1\nvn 0 0 1\nvn 0 0 1\n"
            "f 1//1 2//2 3//3\nf 1//1 3//3 4//4\n");
}

TEST(MeshWriterTest, GlbHasAlignedChunksAndTheBinaryBufferItDescribes) {
  auto fs = NewMemoryFileSystem();
  const std::string glb = Write(fs.get(), "m.glb", true);
  ASSERT_GE(glb.size(), 28u);
  EXPECT_EQ(glb.substr(0, 4), "glTF");
  EXPECT_EQ(Load<uint32_t>(glb, 4), 2u);
  EXPECT_EQ(Load<uint32_t>(glb, 8), glb.size());
  const uint32_t json_bytes = Load<uint32_t>(glb, 12);
  EXPECT_EQ(json_bytes % 4, 0u);
  EXPECT_EQ(glb.substr(16, 4), "JSON");
  const std::string json = glb.substr(20, json_bytes);
  EXPECT_NE(json.find(R"("min":[0,0,2],"max":[1,1,2])"), std::string::npos) << json;
  EXPECT_NE(json.find(R"("byteLength":120})"), std::string::npos) << json;  // 4 vertices · 24 + 6 indices · 4
  const size_t bin = 20 + json_bytes;
  ASSERT_EQ(glb.size(), bin + 8 + 120);
  EXPECT_EQ(Load<uint32_t>(glb, bin), 120u);
  EXPECT_EQ(glb.substr(bin + 4, 4), std::string("BIN\0", 4));
  for (size_t v = 0; v < 4; ++v) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(Load<float>(glb, bin + 8 + 24 * v + 4 * k), kPositions[3 * v + k]);
      EXPECT_EQ(Load<float>(glb, bin + 8 + 24 * v + 12 + 4 * k), kNormals[3 * v + k]);
    }
  }
  for (size_t i = 0; i < kTriangles.size(); ++i) EXPECT_EQ(Load<uint32_t>(glb, bin + 8 + 96 + 4 * i), kTriangles[i]);
}

TEST(MeshWriterTest, AnEmptyMeshIsAValidFileOfEveryFormat) {
  auto fs = NewMemoryFileSystem();
  for (const char* path : {"e.stl", "e.obj", "e.glb", "e.ply"}) {
    auto writer = OpenMeshWriter(fs.get(), path, false);
    ASSERT_TRUE(writer.ok()) << writer.status().message();
    ASSERT_TRUE((*writer)->Finish().ok()) << path;
  }
  EXPECT_EQ(ReadFileToString(fs.get(), "e.stl").value().size(), 84u);
  EXPECT_EQ(ReadFileToString(fs.get(), "e.obj").value(), "# voxstore isosurface\n");
  const std::string glb = ReadFileToString(fs.get(), "e.glb").value();
  EXPECT_EQ(Load<uint32_t>(glb, 8), glb.size());
  EXPECT_EQ(glb.size(), 20 + Load<uint32_t>(glb, 12));  // no BIN chunk
}

TEST(MeshWriterTest, AnAbandonedWriterLeavesNothingBehind) {
  auto fs = NewMemoryFileSystem();
  ASSERT_TRUE(fs->CreateDirs("out").ok());
  for (const char* path : {"out/a.stl", "out/a.obj", "out/a.glb", "out/a.ply"}) {
    auto writer = OpenMeshWriter(fs.get(), path, false);
    ASSERT_TRUE(writer.ok()) << writer.status().message();
    ASSERT_TRUE((*writer)->AddVertices(kPositions, {}).ok());
    ASSERT_TRUE((*writer)->AddTriangles(kTriangles).ok());
  }
  EXPECT_TRUE(fs->ListDir("out")->empty());
}

// The public OpenMeshFile (voxstore/query.h) is the same writer behind the MeshSink interface.
TEST(MeshWriterTest, OpenMeshFileWritesTheFileOpenMeshWriterWrites) {
  auto fs = NewMemoryFileSystem();
  for (const char* name : {"m.stl", "m.obj", "m.glb", "m.ply"}) {
    for (bool normals : {false, true}) {
      auto sink = OpenMeshFile(std::string("public_") + name, normals, fs.get());
      ASSERT_TRUE(sink.ok()) << sink.status().message();
      ASSERT_TRUE((*sink)->AddVertices(kPositions, normals ? kNormals : std::vector<float>{}).ok());
      ASSERT_TRUE((*sink)->AddTriangles(kTriangles).ok());
      ASSERT_TRUE((*sink)->Finish().ok());
      EXPECT_EQ(ReadFileToString(fs.get(), std::string("public_") + name).value(), Write(fs.get(), name, normals))
          << name;
    }
  }
}

}  // namespace
}  // namespace voxstore::query
