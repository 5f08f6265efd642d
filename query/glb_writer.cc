#include "query/glb_writer.h"

#include <array>
#include <charconv>
#include <string>

#include "storage/base/endian.h"

namespace voxstore::query {
namespace {

constexpr uint32_t kGlbMagic = 0x46546C67;       // "glTF"
constexpr uint32_t kJsonChunk = 0x4E4F534A;      // "JSON"
constexpr uint32_t kBinChunk = 0x004E4942;       // "BIN\0"
constexpr int kFloat = 5126, kUnsignedInt = 5125;  // accessor componentType
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;

// "[x,y,z]" in the shortest form that reads back as the same floats.
std::string JsonTriple(const std::array<float, 3>& v) {
  std::string out = "[";
  for (int k = 0; k < 3; ++k) {
    char number[32];
    out.append(number, std::to_chars(number, number + sizeof number, v[k]).ptr);
    out += k < 2 ? "," : "]";
  }
  return out;
}

void EncodeChunkHeader(uint64_t length, uint32_t type, char* out) {
  StoreLE<uint32_t>(out, static_cast<uint32_t>(length));
  StoreLE<uint32_t>(out + 4, type);
}

}  // namespace

GlbWriter::GlbWriter(const Target& target, bool normals)
    : SpooledMeshWriter(target, normals, "glTF uint32 indices", UINT32_MAX) {}

Result<std::unique_ptr<GlbWriter>> GlbWriter::ToFile(FileSystem* fs, const std::string& path, bool normals) {
  std::unique_ptr<GlbWriter> writer(new GlbWriter({fs, path, nullptr, ""}, normals));
  VOXSTORE_RETURN_IF_ERROR(writer->Open());
  return writer;
}

std::string GlbWriter::Json(uint64_t vertex_bytes, uint64_t index_bytes) const {
  const std::string asset = R"({"asset":{"version":"2.0","generator":"voxstore"},"scene":0,)";
  if (index_bytes == 0) return asset + R"("scenes":[{}]})";
  const std::string n = std::to_string(vertices()), stride = std::to_string(vertex_record_bytes());
  std::string json = asset + R"("scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],"meshes":[{"primitives":[{)" +
                     R"("attributes":{"POSITION":0)" + (normals() ? R"(,"NORMAL":1)" : "") + R"(},"indices":)" +
                     (normals() ? "2" : "1") + R"(,"mode":4}]}],"buffers":[{"byteLength":)" +
                     std::to_string(vertex_bytes + index_bytes) + R"(}],"bufferViews":[{"buffer":0,"byteOffset":0,)" +
                     R"("byteLength":)" + std::to_string(vertex_bytes) + R"(,"byteStride":)" + stride +
                     R"(,"target":)" + std::to_string(kArrayBuffer) + R"(},{"buffer":0,"byteOffset":)" +
                     std::to_string(vertex_bytes) + R"(,"byteLength":)" + std::to_string(index_bytes) +
                     R"(,"target":)" + std::to_string(kElementArrayBuffer) + R"(}],"accessors":[)";
  const std::string vec3 = R"(,"componentType":)" + std::to_string(kFloat) + R"(,"count":)" + n + R"(,"type":"VEC3")";
  json += R"({"bufferView":0,"byteOffset":0)" + vec3 + R"(,"min":)" + JsonTriple(lower()) + R"(,"max":)" +
          JsonTriple(upper()) + "},";
  if (normals()) json += R"({"bufferView":0,"byteOffset":12)" + vec3 + "},";
  json += R"({"bufferView":1,"byteOffset":0,"componentType":)" + std::to_string(kUnsignedInt) + R"(,"count":)" +
          std::to_string(3 * triangles()) + R"(,"type":"SCALAR"}]})";
  return json;
}

Status GlbWriter::Assemble() {
  // Both parts of the BIN chunk are multiples of 4 bytes, as accessors require.
  const uint64_t vertex_bytes = triangles() > 0 ? vertices() * vertex_record_bytes() : 0;
  const uint64_t index_bytes = 12 * triangles();
  std::string json = Json(vertex_bytes, index_bytes);
  json.append((4 - json.size() % 4) % 4, ' ');
  const uint64_t bin_bytes = vertex_bytes + index_bytes;
  const uint64_t length = 12 + 8 + json.size() + (bin_bytes > 0 ? 8 + bin_bytes : 0);
  if (length > UINT32_MAX) {
    return Status::Unsupported(std::to_string(length) + " bytes; a glb file holds at most 4 GiB");
  }
  char header[20];
  StoreLE<uint32_t>(header, kGlbMagic);
  StoreLE<uint32_t>(header + 4, 2);
  StoreLE<uint32_t>(header + 8, static_cast<uint32_t>(length));
  EncodeChunkHeader(json.size(), kJsonChunk, header + 12);
  VOXSTORE_RETURN_IF_ERROR(Write(header, sizeof header));
  VOXSTORE_RETURN_IF_ERROR(Write(json.data(), json.size()));
  if (bin_bytes == 0) return Status::Ok();
  char bin[8];
  EncodeChunkHeader(bin_bytes, kBinChunk, bin);
  VOXSTORE_RETURN_IF_ERROR(Write(bin, sizeof bin));
  VOXSTORE_RETURN_IF_ERROR(
      ReadVertices([&](const char* records, size_t count) { return Write(records, count * vertex_record_bytes()); }));
  return ReadTriangles([&](const char* records, size_t count) { return Write(records, 12 * count); });
}

}  // namespace voxstore::query
