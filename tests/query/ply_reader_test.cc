#include "query/ply_reader.h"

#include <string>

#include <gtest/gtest.h>

#include "storage/base/endian.h"

namespace voxstore::query {
namespace {

const std::string kHeader =
    "ply\nformat binary_little_endian 1.0\ncomment made by hand\nelement vertex 3\nproperty float x\n"
    "property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";

std::string Body(int corners = 3, int32_t last_index = 2) {
  std::string body;
  for (int i = 0; i < 9; ++i) {
    char b[4];
    StoreLE(b, static_cast<float>(i) * 0.5f);
    body.append(b, 4);
  }
  body.push_back(static_cast<char>(corners));
  for (int32_t index : {0, 1, last_index}) {
    char b[4];
    StoreLE(b, index);
    body.append(b, 4);
  }
  return body;
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  return text.replace(text.find(from), from.size(), to);
}

TEST(PlyReaderTest, ReadsAHandMadeFile) {
  auto mesh = ParsePly(kHeader + Body(), "m.ply");
  ASSERT_TRUE(mesh.ok()) << mesh.status().message();
  EXPECT_EQ(mesh->vertex_count(), 3u);
  EXPECT_FALSE(mesh->has_normals());
  EXPECT_EQ(mesh->positions[4], 2.0f);
  EXPECT_EQ(mesh->triangles, (std::vector<uint32_t>{0, 1, 2}));
}

TEST(PlyReaderTest, ReadsAFileFromTheFileSystem) {
  auto fs = NewMemoryFileSystem();
  ASSERT_TRUE(WriteFileAtomically(fs.get(), "m.ply", kHeader + Body()).ok());
  EXPECT_TRUE(ReadPly(fs.get(), "m.ply").ok());
  EXPECT_EQ(ReadPly(fs.get(), "missing.ply").status().code(), Status::Code::kNotFound);
}

TEST(PlyReaderTest, MalformedFilesGiveOneLineErrors) {
  const std::string good = kHeader + Body();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"PLY\n" + good.substr(4), "m.ply: not a PLY file: expected 'ply' on the first line"},
      {Replace(good, "binary_little_endian", "ascii"),
       "m.ply: header line 2: format 'format ascii 1.0'; expected binary_little_endian 1.0"},
      {Replace(good, "property float y", "property double y"),
       "m.ply: header line 6 'property double y': expected the voxstore layout (vertex float x y z [nx ny nz], "
       "face list uchar int vertex_indices)"},
      {Replace(good, "element vertex 3", "element vertex x3"), "m.ply: header line 4: vertex count 'x3': expected a number"},
      {kHeader.substr(0, kHeader.size() - 11), "m.ply: header: no end_header line"},
      {Replace(good, "format binary_little_endian 1.0\n", ""), "m.ply: header: no format line"},
      {good.substr(0, good.size() - 1), "m.ply: data is 48 bytes; expected 49 for 3 vertices and 1 triangles"},
      {good + "x", "m.ply: data is 50 bytes; expected 49 for 3 vertices and 1 triangles"},
      {kHeader + Body(4), "m.ply: face 0 has 4 vertices; expected 3"},
      {kHeader + Body(3, 3), "m.ply: face 0 names vertex 3; expected an index below 3"},
      {kHeader + Body(3, -1), "m.ply: face 0 names vertex -1; expected an index below 3"},
  };
  for (const auto& [bytes, message] : cases) {
    auto mesh = ParsePly(bytes, "m.ply");
    ASSERT_FALSE(mesh.ok()) << message;
    EXPECT_EQ(mesh.status().message(), message);
    EXPECT_EQ(mesh.status().message().find('\n'), std::string::npos);
  }
}

}  // namespace
}  // namespace voxstore::query
