#include "query/ply_reader.h"

#include <sstream>
#include <vector>

#include "storage/base/endian.h"

namespace voxstore::query {
namespace {

struct PlyHeader {
  uint64_t vertices = 0, faces = 0;
  bool normals = false;
  size_t data_offset = 0;  // first byte after "end_header\n"
};

// Splits "a b  c" into words.
std::vector<std::string> Words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

Result<uint64_t> ParseCount(const std::string& text, const std::string& what) {
  uint64_t value = 0;
  if (text.empty() || text.size() > 18) return Status::Corruption(what + " count '" + text + "': expected a number");
  for (char c : text) {
    if (c < '0' || c > '9') return Status::Corruption(what + " count '" + text + "': expected a number");
    value = value * 10 + static_cast<uint64_t>(c - '0');
  }
  return value;
}

Result<PlyHeader> ParseHeader(std::string_view bytes) {
  const std::vector<std::string> kVertexProperties = {"x", "y", "z", "nx", "ny", "nz"};
  PlyHeader header;
  enum class Element { kNone, kVertex, kFace } element = Element::kNone;
  int vertex_properties = 0, face_properties = 0, line_number = 0;
  bool saw_format = false, saw_vertex = false, saw_face = false;
  size_t pos = 0;
  while (true) {
    const size_t end = bytes.find('\n', pos);
    if (end == std::string_view::npos) return Status::Corruption("header: no end_header line");
    const std::string line(bytes.substr(pos, end - pos));
    pos = end + 1;
    const std::vector<std::string> w = Words(line);
    const std::string where = "header line " + std::to_string(++line_number);
    if (line_number == 1) {
      if (line != "ply") return Status::Corruption("not a PLY file: expected 'ply' on the first line");
      continue;
    }
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "end_header") break;
    if (w[0] == "format") {
      if (w.size() != 3 || w[1] != "binary_little_endian" || w[2] != "1.0") {
        return Status::Unsupported(where + ": format '" + line + "'; expected binary_little_endian 1.0");
      }
      saw_format = true;
    } else if (w[0] == "element" && w.size() == 3 && w[1] == "vertex" && !saw_vertex && !saw_face) {
      VOXSTORE_ASSIGN_OR_RETURN(header.vertices, ParseCount(w[2], where + ": vertex"));
      element = Element::kVertex;
      saw_vertex = true;
    } else if (w[0] == "element" && w.size() == 3 && w[1] == "face" && saw_vertex && !saw_face) {
      VOXSTORE_ASSIGN_OR_RETURN(header.faces, ParseCount(w[2], where + ": face"));
      element = Element::kFace;
      saw_face = true;
    } else if (w[0] == "property" && element == Element::kVertex && w.size() == 3 && w[1] == "float" &&
               vertex_properties < 6 && w[2] == kVertexProperties[vertex_properties]) {
      ++vertex_properties;
    } else if (w[0] == "property" && element == Element::kFace && face_properties == 0 && w.size() == 5 &&
               w[1] == "list" && w[2] == "uchar" && w[3] == "int" && w[4] == "vertex_indices") {
      ++face_properties;
    } else {
      return Status::Unsupported(where + " '" + line +
                                 "': expected the voxstore layout (vertex float x y z [nx ny nz], "
                                 "face list uchar int vertex_indices)");
    }
  }
  if (!saw_format) return Status::Corruption("header: no format line");
  if (!saw_vertex || !saw_face) return Status::Corruption("header: expected a vertex and a face element");
  if (vertex_properties != 3 && vertex_properties != 6) {
    return Status::Corruption("header: vertex has " + std::to_string(vertex_properties) +
                              " properties; expected x y z or x y z nx ny nz");
  }
  if (face_properties != 1) return Status::Corruption("header: face has no vertex_indices list");
  header.normals = vertex_properties == 6;
  header.data_offset = pos;
  return header;
}

Result<Mesh> ParseBody(std::string_view bytes, const PlyHeader& h) {
  const uint64_t vertex_bytes = h.vertices * (h.normals ? 24 : 12);
  const uint64_t face_bytes = h.faces * 13;
  const uint64_t available = bytes.size() - h.data_offset;
  if (vertex_bytes > available || face_bytes != available - vertex_bytes) {
    return Status::Corruption("data is " + std::to_string(available) + " bytes; expected " +
                              std::to_string(vertex_bytes + face_bytes) + " for " + std::to_string(h.vertices) +
                              " vertices and " + std::to_string(h.faces) + " triangles");
  }
  Mesh mesh;
  const char* p = bytes.data() + h.data_offset;
  mesh.positions.reserve(3 * h.vertices);
  if (h.normals) mesh.normals.reserve(3 * h.vertices);
  for (uint64_t v = 0; v < h.vertices; ++v) {
    for (int k = 0; k < 3; ++k, p += 4) mesh.positions.push_back(LoadLE<float>(p));
    if (!h.normals) continue;
    for (int k = 0; k < 3; ++k, p += 4) mesh.normals.push_back(LoadLE<float>(p));
  }
  mesh.triangles.reserve(3 * h.faces);
  for (uint64_t f = 0; f < h.faces; ++f) {
    const int corners = static_cast<unsigned char>(*p++);
    if (corners != 3) {
      return Status::Corruption("face " + std::to_string(f) + " has " + std::to_string(corners) +
                                " vertices; expected 3");
    }
    for (int k = 0; k < 3; ++k, p += 4) {
      const int32_t index = LoadLE<int32_t>(p);
      if (index < 0 || static_cast<uint64_t>(index) >= h.vertices) {
        return Status::Corruption("face " + std::to_string(f) + " names vertex " + std::to_string(index) +
                                  "; expected an index below " + std::to_string(h.vertices));
      }
      mesh.triangles.push_back(static_cast<uint32_t>(index));
    }
  }
  return mesh;
}

}  // namespace

Result<Mesh> ParsePly(std::string_view bytes, const std::string& name) {
  Result<PlyHeader> header = ParseHeader(bytes);
  if (!header.ok()) return header.status().WithContext(name);
  Result<Mesh> mesh = ParseBody(bytes, *header);
  if (!mesh.ok()) return mesh.status().WithContext(name);
  return mesh;
}

Result<Mesh> ReadPly(FileSystem* fs, const std::string& path) {
  VOXSTORE_ASSIGN_OR_RETURN(std::string bytes, ReadFileToString(fs, path));
  return ParsePly(bytes, path);
}

}  // namespace voxstore::query
