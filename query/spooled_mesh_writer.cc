#include "query/spooled_mesh_writer.h"

#include <algorithm>
#include <cstring>
#include <ostream>
#include <random>
#include <vector>

#include "query/default_init_vector.h"
#include "storage/base/endian.h"

namespace voxstore::query {

// A buffered, append-only temporary file.
class SpooledMeshWriter::Spool {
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

SpooledMeshWriter::SpooledMeshWriter(const Target& target, bool normals, const char* format, uint64_t max_vertices)
    : fs_(target.fs),
      name_(target.out ? "<stdout>" : target.path),
      path_(target.out ? "" : target.path),
      out_(target.out),
      spool_prefix_(target.out ? JoinPath(target.spool_dir, "voxstore-mesh-" + RandomSuffix()) : target.path),
      normals_(normals),
      format_(format),
      max_vertices_(max_vertices) {}

SpooledMeshWriter::~SpooledMeshWriter() { RemoveTemporaries(); }

Status SpooledMeshWriter::Open() {
  vertex_spool_ = std::make_unique<Spool>(fs_, spool_prefix_ + ".vertices.tmp");
  face_spool_ = std::make_unique<Spool>(fs_, spool_prefix_ + ".faces.tmp");
  VOXSTORE_RETURN_IF_ERROR(vertex_spool_->Open().WithContext(name_));
  return face_spool_->Open().WithContext(name_);
}

const std::string& SpooledMeshWriter::vertex_spool_path() const { return vertex_spool_->path(); }

Status SpooledMeshWriter::AddVertices(std::span<const float> positions, std::span<const float> normals) {
  VOXSTORE_RETURN_IF_ERROR(failure_);
  if (finished_) return Status::InvalidArgument(name_ + ": vertices added after Finish()");
  if (positions.size() % 3 != 0 || normals.size() != (normals_ ? positions.size() : 0)) {
    return Status::InvalidArgument(name_ + ": " + std::to_string(positions.size()) + " coordinates and " +
                                   std::to_string(normals.size()) + " normal components; expected " +
                                   (normals_ ? "equal multiples of 3" : "a multiple of 3 and no normals"));
  }
  const size_t count = positions.size() / 3;
  if (vertices_ + count > max_vertices_) {
    return failure_ = Status::Unsupported(name_ + ": more than " + std::to_string(max_vertices_) + " vertices; " +
                                          format_ + " cannot address them");
  }
  if (vertices_ == 0 && count > 0) lower_ = upper_ = {positions[0], positions[1], positions[2]};
  // Records are encoded straight into the spool's buffer, as many at a time as it holds.
  const size_t record_bytes = vertex_record_bytes(), per_chunk = kSpoolBufferBytes / record_bytes;
  for (size_t first = 0; first < count; first += per_chunk) {
    const size_t n = std::min(per_chunk, count - first);
    Result<char*> out = vertex_spool_->Extend(n * record_bytes);
    if (!out.ok()) return failure_ = out.status().WithContext(name_);
    char* record = *out;
    for (size_t v = first; v < first + n; ++v, record += record_bytes) {
      for (int k = 0; k < 3; ++k) {
        const float p = positions[3 * v + k];
        lower_[k] = std::min(lower_[k], p);
        upper_[k] = std::max(upper_[k], p);
        StoreLE(record + 4 * k, p);
      }
      if (normals_) {
        for (int k = 0; k < 3; ++k) StoreLE(record + 12 + 4 * k, normals[3 * v + k]);
      }
    }
  }
  vertices_ += count;
  return Status::Ok();
}

Status SpooledMeshWriter::AddTriangles(std::span<const uint32_t> indices) {
  VOXSTORE_RETURN_IF_ERROR(failure_);
  if (finished_) return Status::InvalidArgument(name_ + ": triangles added after Finish()");
  if (indices.size() % 3 != 0) {
    return Status::InvalidArgument(name_ + ": " + std::to_string(indices.size()) +
                                   " triangle indices; expected a multiple of 3");
  }
  constexpr size_t kRecordBytes = 12, kPerChunk = kSpoolBufferBytes / kRecordBytes;
  const size_t count = indices.size() / 3;
  for (size_t first = 0; first < count; first += kPerChunk) {
    const size_t n = std::min(kPerChunk, count - first);
    Result<char*> out = face_spool_->Extend(n * kRecordBytes);
    if (!out.ok()) return failure_ = out.status().WithContext(name_);
    char* record = *out;
    for (size_t i = 3 * first; i < 3 * (first + n); ++i, record += 4) {
      if (indices[i] >= vertices_) {
        return failure_ = Status::InvalidArgument(name_ + ": triangle names vertex " + std::to_string(indices[i]) +
                                                  "; only " + std::to_string(vertices_) + " vertices added");
      }
      StoreLE(record, indices[i]);
    }
  }
  triangles_ += count;
  return Status::Ok();
}

Status SpooledMeshWriter::Write(const void* data, size_t n) {
  const char* bytes = static_cast<const char*>(data);
  while (n > 0) {
    const size_t take = std::min(n, kSpoolBufferBytes - output_buffer_.size());
    output_buffer_.append(bytes, take);
    bytes += take;
    n -= take;
    if (output_buffer_.size() == kSpoolBufferBytes) VOXSTORE_RETURN_IF_ERROR(Flush());
  }
  return Status::Ok();
}

Status SpooledMeshWriter::Flush() {
  if (output_buffer_.empty()) return Status::Ok();
  if (assembly_) {
    VOXSTORE_RETURN_IF_ERROR(assembly_->Append(output_buffer_.data(), output_buffer_.size()));
  } else if (!out_->write(output_buffer_.data(), static_cast<std::streamsize>(output_buffer_.size()))) {
    return Status::IOError("write failed");
  }
  output_buffer_.clear();
  return Status::Ok();
}

Status SpooledMeshWriter::ReadSpool(const Spool& spool, size_t record_bytes, const Batch& batch) {
  VOXSTORE_ASSIGN_OR_RETURN(auto in, fs_->NewReadableFile(spool.path()));
  DefaultInitVector<char> buffer(kSpoolBufferBytes / record_bytes * record_bytes);
  const uint64_t size = in->Size();
  for (uint64_t offset = 0; offset < size;) {
    const size_t want = static_cast<size_t>(std::min<uint64_t>(buffer.size(), size - offset));
    for (size_t got = 0; got < want;) {
      VOXSTORE_ASSIGN_OR_RETURN(size_t n, in->ReadAt(offset + got, buffer.data() + got, want - got));
      if (n == 0) return Status::IOError(spool.path() + ": ended at byte " + std::to_string(offset + got));
      got += n;
    }
    VOXSTORE_RETURN_IF_ERROR(batch(buffer.data(), want / record_bytes));
    offset += want;
  }
  return Status::Ok();
}

Status SpooledMeshWriter::ReadVertices(const Batch& batch) {
  return ReadSpool(*vertex_spool_, vertex_record_bytes(), batch);
}

Status SpooledMeshWriter::ReadTriangles(const Batch& batch) { return ReadSpool(*face_spool_, 12, batch); }

Status SpooledMeshWriter::AssembleAndPublish() {
  VOXSTORE_RETURN_IF_ERROR(vertex_spool_->Close());
  VOXSTORE_RETURN_IF_ERROR(face_spool_->Close());
  output_buffer_.reserve(kSpoolBufferBytes);
  if (out_ != nullptr) {
    VOXSTORE_RETURN_IF_ERROR(Assemble());
    VOXSTORE_RETURN_IF_ERROR(Flush());
    return out_->flush() ? Status::Ok() : Status::IOError("write failed");
  }
  const std::string assembly = path_ + ".tmp";
  VOXSTORE_ASSIGN_OR_RETURN(assembly_, fs_->NewWritableFile(assembly));
  assembly_created_ = true;
  VOXSTORE_RETURN_IF_ERROR(Assemble());
  VOXSTORE_RETURN_IF_ERROR(Flush());
  VOXSTORE_RETURN_IF_ERROR(assembly_->Sync());
  VOXSTORE_RETURN_IF_ERROR(assembly_->Close());
  assembly_.reset();
  VOXSTORE_RETURN_IF_ERROR(fs_->RenameFile(assembly, path_));
  assembly_created_ = false;
  return fs_->SyncDir(ParentDir(path_));
}

Status SpooledMeshWriter::Finish() {
  VOXSTORE_RETURN_IF_ERROR(failure_);
  if (finished_) return Status::InvalidArgument(name_ + ": Finish() called twice");
  Status s = AssembleAndPublish();
  RemoveTemporaries();
  if (!s.ok()) return failure_ = s.WithContext(name_);
  finished_ = true;
  return Status::Ok();
}

void SpooledMeshWriter::RemoveTemporaries() {
  if (vertex_spool_) vertex_spool_->Remove();
  if (face_spool_) face_spool_->Remove();
  assembly_.reset();
  if (assembly_created_) (void)fs_->RemoveFile(path_ + ".tmp");
  assembly_created_ = false;
}

}  // namespace voxstore::query
