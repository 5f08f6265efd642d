#include "query/stl_writer.h"

#include <array>
#include <cmath>
#include <cstring>
#include <vector>

#include "query/default_init_vector.h"
#include "storage/base/endian.h"

namespace voxstore::query {
namespace {

using Vec3 = std::array<float, 3>;

// Random access to the vertex spool's positions: a direct-mapped cache of fixed-size pages.
// Triangles name nearby vertices (the merger emits both block by block), so few pages are read.
class VertexPages {
 public:
  VertexPages(const ReadableFile* file, size_t record_bytes)
      : file_(file), record_bytes_(record_bytes), page_of_(StlWriter::kCachePages, UINT64_MAX),
        pages_(StlWriter::kCachePages * StlWriter::kPageVertices * record_bytes) {}

  Result<Vec3> Position(uint32_t vertex) {
    const uint64_t page = vertex / StlWriter::kPageVertices;
    const size_t slot = page % StlWriter::kCachePages, page_bytes = StlWriter::kPageVertices * record_bytes_;
    char* data = pages_.data() + slot * page_bytes;
    if (page_of_[slot] != page) {
      const uint64_t offset = page * page_bytes;
      const size_t want = static_cast<size_t>(std::min<uint64_t>(page_bytes, file_->Size() - offset));
      for (size_t got = 0; got < want;) {
        VOXSTORE_ASSIGN_OR_RETURN(size_t n, file_->ReadAt(offset + got, data + got, want - got));
        if (n == 0) return Status::IOError(file_->path() + ": ended at byte " + std::to_string(offset + got));
        got += n;
      }
      page_of_[slot] = page;
    }
    const char* record = data + (vertex % StlWriter::kPageVertices) * record_bytes_;
    return Vec3{LoadLE<float>(record), LoadLE<float>(record + 4), LoadLE<float>(record + 8)};
  }

 private:
  const ReadableFile* file_;
  size_t record_bytes_;
  std::vector<uint64_t> page_of_;  // the page each slot holds, UINT64_MAX when empty
  DefaultInitVector<char> pages_;
};

Vec3 UnitNormal(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 u{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const Vec3 n{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  const float length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (!(length > 0)) return {0, 0, 0};
  return {n[0] / length, n[1] / length, n[2] / length};
}

}  // namespace

StlWriter::StlWriter(const Target& target, bool normals)
    : SpooledMeshWriter(target, normals, "STL", UINT32_MAX) {}

Result<std::unique_ptr<StlWriter>> StlWriter::ToFile(FileSystem* fs, const std::string& path, bool normals) {
  std::unique_ptr<StlWriter> writer(new StlWriter({fs, path, nullptr, ""}, normals));
  VOXSTORE_RETURN_IF_ERROR(writer->Open());
  return writer;
}

Status StlWriter::Assemble() {
  if (triangles() > kMaxTriangles) {
    return Status::Unsupported("more than " + std::to_string(kMaxTriangles) + " triangles; STL cannot count them");
  }
  static constexpr char kTitle[] = "binary STL: voxstore isosurface";
  char header[84] = {};
  std::memcpy(header, kTitle, sizeof kTitle - 1);
  StoreLE<uint32_t>(header + 80, static_cast<uint32_t>(triangles()));
  VOXSTORE_RETURN_IF_ERROR(Write(header, sizeof header));
  VOXSTORE_ASSIGN_OR_RETURN(auto spool, fs()->NewReadableFile(vertex_spool_path()));
  VertexPages pages(spool.get(), vertex_record_bytes());
  DefaultInitVector<char> out;
  return ReadTriangles([&](const char* records, size_t count) -> Status {
    out.resize(count * 50);
    for (size_t t = 0; t < count; ++t) {
      std::array<Vec3, 3> v;
      for (int k = 0; k < 3; ++k) {
        VOXSTORE_ASSIGN_OR_RETURN(v[k], pages.Position(LoadLE<uint32_t>(records + 12 * t + 4 * k)));
      }
      const Vec3 n = UnitNormal(v[0], v[1], v[2]);
      char* record = out.data() + 50 * t;
      for (int k = 0; k < 3; ++k) StoreLE(record + 4 * k, n[k]);
      for (int j = 0; j < 3; ++j) {
        for (int k = 0; k < 3; ++k) StoreLE(record + 12 + 12 * j + 4 * k, v[j][k]);
      }
      StoreLE<uint16_t>(record + 48, 0);
    }
    return Write(out.data(), out.size());
  });
}

}  // namespace voxstore::query
