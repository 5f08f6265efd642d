#include "query/ply_writer.h"

#include <algorithm>
#include <cstring>
#include <ostream>
#include <random>
#include <vector>

#include "query/default_init_vector.h"
#include "storage/base/endian.h"

namespace voxstore::query {

// A buffered, append-only temporary file.
class PlyWriter::Spool {
 public:
  Spool(FileSystem* fs, std::string path) : fs_(fs), path_(std::move(path)) {}

  Status Open() {
    VOXSTORE_ASSIGN_OR_RETURN(file_, fs_->NewWritableFile(path_));
    created_ = true;
    buffer_.reserve(kSpoolBufferBytes);
    return Status::Ok();
  }
  // Appends n bytes for the caller to fill through the returned pointer, valid until the next
  // call; REQUIRES n <= kSpoolBufferBytes.
  Result<char*> Extend(size_t n) {
    if (buffer_.size() + n > kSpoolBufferBytes) VOXSTORE_RETURN_IF_ERROR(Flush());
    buffer_.resize(buffer_.size() + n);
    return buffer_.data() + buffer_.size() - n;
  }
  Status Close() {
    VOXSTORE_RETURN_IF_ERROR(Flush());
    return file_->Close();
  }
  void Remove() {
    file_.reset();
    if (created_) (void)fs_->RemoveFile(path_);
    created_ = false;
  }
  const std::string& path() const { return path_; }

 private:
  Status Flush() {
    if (!buffer_.empty()) VOXSTORE_RETURN_IF_ERROR(file_->Append(buffer_.data(), buffer_.size()));
    buffer_.clear();
    return Status::Ok();
  }
  FileSystem* fs_;
  std::string path_;
  std::unique_ptr<WritableFile> file_;
  DefaultInitVector<char> buffer_;  // filled in full by Extend()'s callers
  bool created_ = false;
};

namespace {

std::string RandomSuffix() {
  std::random_device device;
  const uint64_t bits = (static_cast<uint64_t>(device()) << 32) ^ device();
  static const char kHex[] = "0123456789abcdef";
  std::string suffix;
  for (int shift = 60; shift >= 0; shift -= 4) suffix += kHex[(bits >> shift) & 15];
  return suffix;
}

}  // namespace

PlyWriter::PlyWriter(FileSystem* fs, std::string name, std::string path, std::ostream* out, bool normals)
    : fs_(fs), name_(std::move(name)), path_(std::move(path)), out_(out), normals_(normals) {}

PlyWriter::~PlyWriter() { RemoveTemporaries(); }

Result<std::unique_ptr<PlyWriter>> PlyWriter::ToFile(FileSystem* fs, const std::string& path, bool normals) {
  std::unique_ptr<PlyWriter> writer(new PlyWriter(fs, path, path, nullptr, normals));
  VOXSTORE_RETURN_IF_ERROR(writer->Open(path));
  return writer;
}

Result<std::unique_ptr<PlyWriter>> PlyWriter::ToStream(FileSystem* fs, const std::string& spool_dir,
                                                       std::ostream* out, bool normals) {
  std::unique_ptr<PlyWriter> writer(new PlyWriter(fs, "<stdout>", "", out, normals));
  VOXSTORE_RETURN_IF_ERROR(writer->Open(JoinPath(spool_dir, "voxstore-mesh-" + RandomSuffix())));
  return writer;
}

Status PlyWriter::Open(const std::string& spool_prefix) {
  vertex_spool_ = std::make_unique<Spool>(fs_, spool_prefix + ".vertices.tmp");
  face_spool_ = std::make_unique<Spool>(fs_, spool_prefix + ".faces.tmp");
  VOXSTORE_RETURN_IF_ERROR(vertex_spool_->Open().WithContext(name_));
  return face_spool_->Open().WithContext(name_);
}

Status PlyWriter::AddVertices(std::span<const float> positions, std::span<const float> normals) {
  VOXSTORE_RETURN_IF_ERROR(failure_);
  if (finished_) return Status::InvalidArgument(name_ + ": vertices added after Finish()");
  if (positions.size() % 3 != 0 || normals.size() != (normals_ ? positions.size() : 0)) {
    return Status::InvalidArgument(name_ + ": " + std::to_string(positions.size()) + " coordinates and " +
                                   std::to_string(normals.size()) + " normal components; expected " +
                                   (normals_ ? "equal multiples of 3" : "a multiple of 3 and no normals"));
  }
  const size_t count = positions.size() / 3;
  if (vertices_ + count > kMaxVertices) {
    return failure_ = Status::Unsupported(name_ + ": more than " + std::to_string(kMaxVertices) +
                                          " vertices; PLY int vertex indices cannot address them");
  }
  // Records are encoded straight into the spool's buffer, as many at a time as it holds.
  const size_t record_bytes = normals_ ? 24 : 12, per_chunk = kSpoolBufferBytes / record_bytes;
  for (size_t first = 0; first < count; first += per_chunk) {
    const size_t n = std::min(per_chunk, count - first);
    Result<char*> out = vertex_spool_->Extend(n * record_bytes);
    if (!out.ok()) return failure_ = out.status().WithContext(name_);
    char* record = *out;
    for (size_t v = first; v < first + n; ++v, record += record_bytes) {
      for (int k = 0; k < 3; ++k) StoreLE(record + 4 * k, positions[3 * v + k]);
      if (normals_) {
        for (int k = 0; k < 3; ++k) StoreLE(record + 12 + 4 * k, normals[3 * v + k]);
      }
    }
  }
  vertices_ += count;
  return Status::Ok();
}

Status PlyWriter::AddTriangles(std::span<const uint32_t> indices) {
  VOXSTORE_RETURN_IF_ERROR(failure_);
  if (finished_) return Status::InvalidArgument(name_ + ": triangles added after Finish()");
  if (indices.size() % 3 != 0) {
    return Status::InvalidArgument(name_ + ": " + std::to_string(indices.size()) +
                                   " triangle indices; expected a multiple of 3");
  }
  constexpr size_t kRecordBytes = 13, kPerChunk = kSpoolBufferBytes / kRecordBytes;
  const size_t count = indices.size() / 3;
  for (size_t first = 0; first < count; first += kPerChunk) {
    const size_t n = std::min(kPerChunk, count - first);
    Result<char*> out = face_spool_->Extend(n * kRecordBytes);
    if (!out.ok()) return failure_ = out.status().WithContext(name_);
    char* record = *out;
    for (size_t t = 3 * first; t < 3 * (first + n); t += 3, record += kRecordBytes) {
      record[0] = 3;
      for (int k = 0; k < 3; ++k) {
        if (indices[t + k] >= vertices_) {
          return failure_ = Status::InvalidArgument(name_ + ": triangle names vertex " +
                                                    std::to_string(indices[t + k]) + "; only " +
                                                    std::to_string(vertices_) + " vertices added");
        }
        StoreLE(record + 1 + 4 * k, static_cast<int32_t>(indices[t + k]));
      }
    }
  }
  triangles_ += indices.size() / 3;
  return Status::Ok();
}

std::string PlyWriter::Header() const {
  std::string header =
      "ply\nformat binary_little_endian 1.0\ncomment voxstore isosurface in voxel space\nelement vertex " +
      std::to_string(vertices_) + "\nproperty float x\nproperty float y\nproperty float z\n";
  if (normals_) header += "property float nx\nproperty float ny\nproperty float nz\n";
  header +=
      "element face " + std::to_string(triangles_) + "\nproperty list uchar int vertex_indices\nend_header\n";
  return header;
}

Status PlyWriter::CopySpool(const Spool& spool, WritableFile* file) {
  VOXSTORE_ASSIGN_OR_RETURN(auto in, fs_->NewReadableFile(spool.path()));
  std::vector<char> buffer(kSpoolBufferBytes);
  const uint64_t size = in->Size();
  for (uint64_t offset = 0; offset < size;) {
    VOXSTORE_ASSIGN_OR_RETURN(size_t n, in->ReadAt(offset, buffer.data(), buffer.size()));
    if (n == 0) return Status::IOError(spool.path() + ": ended at byte " + std::to_string(offset));
    if (file != nullptr) {
      VOXSTORE_RETURN_IF_ERROR(file->Append(buffer.data(), n));
    } else if (!out_->write(buffer.data(), static_cast<std::streamsize>(n))) {
      return Status::IOError("write failed");
    }
    offset += n;
  }
  return Status::Ok();
}

Status PlyWriter::Assemble() {
  VOXSTORE_RETURN_IF_ERROR(vertex_spool_->Close());
  VOXSTORE_RETURN_IF_ERROR(face_spool_->Close());
  const std::string header = Header();
  if (out_ != nullptr) {
    if (!out_->write(header.data(), static_cast<std::streamsize>(header.size()))) {
      return Status::IOError("write failed");
    }
    VOXSTORE_RETURN_IF_ERROR(CopySpool(*vertex_spool_, nullptr));
    VOXSTORE_RETURN_IF_ERROR(CopySpool(*face_spool_, nullptr));
    if (!out_->flush()) return Status::IOError("write failed");
    return Status::Ok();
  }
  const std::string assembly = path_ + ".tmp";
  VOXSTORE_ASSIGN_OR_RETURN(auto file, fs_->NewWritableFile(assembly));
  assembly_created_ = true;
  VOXSTORE_RETURN_IF_ERROR(file->Append(header.data(), header.size()));
  VOXSTORE_RETURN_IF_ERROR(CopySpool(*vertex_spool_, file.get()));
  VOXSTORE_RETURN_IF_ERROR(CopySpool(*face_spool_, file.get()));
  VOXSTORE_RETURN_IF_ERROR(file->Sync());
  VOXSTORE_RETURN_IF_ERROR(file->Close());
  VOXSTORE_RETURN_IF_ERROR(fs_->RenameFile(assembly, path_));
  assembly_created_ = false;
  return fs_->SyncDir(ParentDir(path_));
}

Status PlyWriter::Finish() {
  VOXSTORE_RETURN_IF_ERROR(failure_);
  if (finished_) return Status::InvalidArgument(name_ + ": Finish() called twice");
  Status s = Assemble();
  RemoveTemporaries();
  if (!s.ok()) return failure_ = s.WithContext(name_);
  finished_ = true;
  return Status::Ok();
}

void PlyWriter::RemoveTemporaries() {
  if (vertex_spool_) vertex_spool_->Remove();
  if (face_spool_) face_spool_->Remove();
  if (assembly_created_) (void)fs_->RemoveFile(path_ + ".tmp");
  assembly_created_ = false;
}

}  // namespace voxstore::query
