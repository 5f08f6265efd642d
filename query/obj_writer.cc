#include "query/obj_writer.h"

#include <charconv>
#include <cstdint>
#include <string>

#include "storage/base/endian.h"

namespace voxstore::query {
namespace {

// Appends the shortest text that reads back as `v`.
template <typename T>
void AppendNumber(std::string* out, T v) {
  char number[32];
  out->append(number, std::to_chars(number, number + sizeof number, v).ptr);
}

// "v x y z" or "vn x y z" from a vertex record's three floats at `record`.
void AppendVertexLine(std::string* out, const char* prefix, const char* record) {
  out->append(prefix);
  for (int k = 0; k < 3; ++k) {
    out->push_back(' ');
    AppendNumber(out, LoadLE<float>(record + 4 * k));
  }
  out->push_back('\n');
}

// "f a b c" (or "f a//a b//b c//c" with normals) from a triangle's three uint32 indices.
void AppendFaceLine(std::string* out, const char* record, bool normals) {
  out->push_back('f');
  for (int k = 0; k < 3; ++k) {
    const uint64_t number = uint64_t{LoadLE<uint32_t>(record + 4 * k)} + 1;
    out->push_back(' ');
    AppendNumber(out, number);
    if (normals) {
      out->append("//");
      AppendNumber(out, number);
    }
  }
  out->push_back('\n');
}

}  // namespace

ObjWriter::ObjWriter(const Target& target, bool normals)
    : SpooledMeshWriter(target, normals, "OBJ", UINT32_MAX) {}

Result<std::unique_ptr<ObjWriter>> ObjWriter::ToFile(FileSystem* fs, const std::string& path, bool normals) {
  std::unique_ptr<ObjWriter> writer(new ObjWriter({fs, path, nullptr, ""}, normals));
  VOXSTORE_RETURN_IF_ERROR(writer->Open());
  return writer;
}

Status ObjWriter::Assemble() {
  static constexpr char kComment[] = "# voxstore isosurface\n";
  VOXSTORE_RETURN_IF_ERROR(Write(kComment, sizeof kComment - 1));
  std::string text;
  // A batch of `v` (offset 0) or `vn` (offset 12) lines from the vertex records.
  auto vertex_lines = [&](const char* prefix, size_t offset) {
    return [&, prefix, offset](const char* records, size_t count) {
      text.clear();
      for (size_t i = 0; i < count; ++i) AppendVertexLine(&text, prefix, records + vertex_record_bytes() * i + offset);
      return Write(text.data(), text.size());
    };
  };
  VOXSTORE_RETURN_IF_ERROR(ReadVertices(vertex_lines("v", 0)));
  if (normals()) VOXSTORE_RETURN_IF_ERROR(ReadVertices(vertex_lines("vn", 12)));
  return ReadTriangles([&](const char* records, size_t count) {
    text.clear();
    for (size_t i = 0; i < count; ++i) AppendFaceLine(&text, records + 12 * i, normals());
    return Write(text.data(), text.size());
  });
}

}  // namespace voxstore::query
