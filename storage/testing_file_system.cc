#include "storage/testing_file_system.h"

#include <algorithm>
#include <iterator>
#include <utility>

namespace voxstore {

// ---- FaultInjectingFileSystem ----

class FaultInjectingFileSystem::Readable final : public ReadableFile {
 public:
  Readable(const FaultInjectingFileSystem* fs, std::unique_ptr<ReadableFile> base)
      : fs_(fs), base_(std::move(base)) {}
  Result<size_t> ReadAt(uint64_t offset, void* buf, size_t n) const override {
    VOXSTORE_ASSIGN_OR_RETURN(size_t got, base_->ReadAt(offset, buf, n));
    fs_->ApplyReadFaults(base_->path(), offset, static_cast<char*>(buf), &got);
    return got;
  }
  uint64_t Size() const override { return base_->Size(); }
  size_t alignment() const override { return base_->alignment(); }
  void DropCache() const override { base_->DropCache(); }
  const std::string& path() const override { return base_->path(); }

 private:
  const FaultInjectingFileSystem* fs_;
  std::unique_ptr<ReadableFile> base_;
};

class FaultInjectingFileSystem::Writable final : public WritableFile {
 public:
  Writable(FaultInjectingFileSystem* fs, std::string path, std::unique_ptr<WritableFile> base)
      : fs_(fs), path_(std::move(path)), base_(std::move(base)) {}
  Status Append(const void* data, size_t n) override {
    VOXSTORE_RETURN_IF_ERROR(fs_->BeforeAppend(path_));
    return base_->Append(data, n);
  }
  Status Sync() override {
    VOXSTORE_RETURN_IF_ERROR(base_->Sync());
    fs_->OnSync(path_, base_->Size());
    return Status::Ok();
  }
  Status Close() override { return base_->Close(); }
  uint64_t Size() const override { return base_->Size(); }

 private:
  FaultInjectingFileSystem* fs_;
  std::string path_;
  std::unique_ptr<WritableFile> base_;
};

void FaultInjectingFileSystem::FailNthWrite(uint64_t n, const std::string& path_substring) {
  std::lock_guard<std::mutex> lock(mu_);
  fail_countdown_ = n;
  fail_substring_ = path_substring;
}

void FaultInjectingFileSystem::FailRenames(bool on) {
  std::lock_guard<std::mutex> lock(mu_);
  fail_renames_ = on;
}

void FaultInjectingFileSystem::ShortReads(const std::string& path_substring, size_t max_bytes) {
  std::lock_guard<std::mutex> lock(mu_);
  short_reads_ = true;
  short_substring_ = path_substring;
  short_max_bytes_ = max_bytes;
}

void FaultInjectingFileSystem::ShortReadsCovering(const std::string& path, uint64_t offset) {
  std::lock_guard<std::mutex> lock(mu_);
  short_covering_path_ = path;
  short_covering_offset_ = offset;
}

void FaultInjectingFileSystem::FlipBit(const std::string& path, uint64_t offset, int bit) {
  std::lock_guard<std::mutex> lock(mu_);
  flips_.push_back({path, offset, bit & 7});
}

void FaultInjectingFileSystem::ClearFaults() {
  std::lock_guard<std::mutex> lock(mu_);
  fail_countdown_ = 0;
  fail_renames_ = false;
  short_reads_ = false;
  short_covering_offset_.reset();
  flips_.clear();
}

uint64_t FaultInjectingFileSystem::appends() const {
  std::lock_guard<std::mutex> lock(mu_);
  return appends_;
}

Status FaultInjectingFileSystem::BeforeAppend(const std::string& path) {
  std::lock_guard<std::mutex> lock(mu_);
  ++appends_;
  if (fail_countdown_ > 0 && path.find(fail_substring_) != std::string::npos && --fail_countdown_ == 0) {
    return Status::IOError(path + ": injected write failure");
  }
  return Status::Ok();
}

void FaultInjectingFileSystem::OnSync(const std::string& path, uint64_t synced_size) {
  std::lock_guard<std::mutex> lock(mu_);
  synced_size_[path] = synced_size;
}

void FaultInjectingFileSystem::ApplyReadFaults(const std::string& path, uint64_t offset, char* buf,
                                               size_t* n) const {
  std::lock_guard<std::mutex> lock(mu_);
  if (short_reads_ && path.find(short_substring_) != std::string::npos) *n = std::min(*n, short_max_bytes_);
  if (short_covering_offset_ && short_covering_path_ == path && *short_covering_offset_ >= offset &&
      *short_covering_offset_ - offset < *n) {
    *n /= 2;
  }
  for (const BitFlip& flip : flips_) {
    if (flip.path == path && flip.offset >= offset && flip.offset - offset < *n) {
      buf[flip.offset - offset] = static_cast<char>(buf[flip.offset - offset] ^ (1 << flip.bit));
    }
  }
}

Result<std::unique_ptr<ReadableFile>> FaultInjectingFileSystem::NewReadableFile(const std::string& path,
                                                                                const FileOptions& options) {
  VOXSTORE_ASSIGN_OR_RETURN(auto file, base()->NewReadableFile(path, options));
  return std::unique_ptr<ReadableFile>(new Readable(this, std::move(file)));
}

Result<std::unique_ptr<WritableFile>> FaultInjectingFileSystem::NewWritableFile(const std::string& path,
                                                                                const FileOptions& options) {
  VOXSTORE_ASSIGN_OR_RETURN(auto file, base()->NewWritableFile(path, options));
  {
    std::lock_guard<std::mutex> lock(mu_);
    synced_size_[path] = 0;
  }
  return std::unique_ptr<WritableFile>(new Writable(this, path, std::move(file)));
}

Status FaultInjectingFileSystem::RenameFile(const std::string& from, const std::string& to) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (fail_renames_) return Status::IOError(from + ": injected rename failure");
  }
  VOXSTORE_RETURN_IF_ERROR(base()->RenameFile(from, to));
  std::lock_guard<std::mutex> lock(mu_);
  auto it = synced_size_.find(from);
  if (it == synced_size_.end()) {
    synced_size_.erase(to);  // `from` predates this wrapper: durable as a whole
  } else {
    synced_size_[to] = it->second;
    synced_size_.erase(from);
  }
  return Status::Ok();
}

Status FaultInjectingFileSystem::RemoveFile(const std::string& path) {
  VOXSTORE_RETURN_IF_ERROR(base()->RemoveFile(path));
  std::lock_guard<std::mutex> lock(mu_);
  synced_size_.erase(path);
  return Status::Ok();
}

Status FaultInjectingFileSystem::DropUnsyncedData() {
  std::map<std::string, uint64_t> files;
  {
    std::lock_guard<std::mutex> lock(mu_);
    files = synced_size_;
  }
  for (const auto& [path, synced] : files) {
    if (!base()->FileExists(path)) continue;
    VOXSTORE_ASSIGN_OR_RETURN(uint64_t size, base()->GetFileSize(path));
    if (size <= synced) continue;
    std::string kept(synced, '\0');
    {
      VOXSTORE_ASSIGN_OR_RETURN(auto in, base()->NewReadableFile(path));
      VOXSTORE_ASSIGN_OR_RETURN(size_t got, in->ReadAt(0, kept.data(), kept.size()));
      if (got != kept.size()) return Status::IOError(path + ": short read while dropping unsynced data");
    }
    VOXSTORE_ASSIGN_OR_RETURN(auto out, base()->NewWritableFile(path));
    VOXSTORE_RETURN_IF_ERROR(out->Append(kept.data(), kept.size()));
    VOXSTORE_RETURN_IF_ERROR(out->Sync());
    VOXSTORE_RETURN_IF_ERROR(out->Close());
  }
  return Status::Ok();
}

// ---- RecordingFileSystem ----

class RecordingFileSystem::Readable final : public ReadableFile {
 public:
  Readable(RecordingFileSystem* fs, std::unique_ptr<ReadableFile> base) : fs_(fs), base_(std::move(base)) {}
  Result<size_t> ReadAt(uint64_t offset, void* buf, size_t n) const override {
    fs_->Log({base_->path(), offset, n});
    return base_->ReadAt(offset, buf, n);
  }
  uint64_t Size() const override { return base_->Size(); }
  size_t alignment() const override { return base_->alignment(); }
  void DropCache() const override { base_->DropCache(); }
  const std::string& path() const override { return base_->path(); }

 private:
  RecordingFileSystem* fs_;
  std::unique_ptr<ReadableFile> base_;
};

std::vector<ReadRecord> RecordingFileSystem::reads() const {
  std::lock_guard<std::mutex> lock(mu_);
  return reads_;
}

std::vector<ReadRecord> RecordingFileSystem::ReadsOf(const std::string& path) const {
  std::lock_guard<std::mutex> lock(mu_);
  std::vector<ReadRecord> out;
  std::copy_if(reads_.begin(), reads_.end(), std::back_inserter(out),
               [&](const ReadRecord& r) { return r.path == path; });
  return out;
}

void RecordingFileSystem::Clear() {
  std::lock_guard<std::mutex> lock(mu_);
  reads_.clear();
}

void RecordingFileSystem::Log(ReadRecord record) {
  std::lock_guard<std::mutex> lock(mu_);
  reads_.push_back(std::move(record));
}

Result<std::unique_ptr<ReadableFile>> RecordingFileSystem::NewReadableFile(const std::string& path,
                                                                           const FileOptions& options) {
  VOXSTORE_ASSIGN_OR_RETURN(auto file, base()->NewReadableFile(path, options));
  return std::unique_ptr<ReadableFile>(new Readable(this, std::move(file)));
}

}  // namespace voxstore
