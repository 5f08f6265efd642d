#include "voxstore/file_system.h"

namespace voxstore {

std::string ParentDir(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

std::string JoinPath(const std::string& dir, const std::string& name) {
  if (dir.empty() || dir == ".") return name;
  if (dir.back() == '/') return dir + name;
  return dir + "/" + name;
}

Result<std::string> ReadFileToString(FileSystem* fs, const std::string& path) {
  VOXSTORE_ASSIGN_OR_RETURN(auto file, fs->NewReadableFile(path));
  std::string data(file->Size(), '\0');
  VOXSTORE_ASSIGN_OR_RETURN(size_t n, file->ReadAt(0, data.data(), data.size()));
  if (n != data.size()) return Status::IOError(path + ": short read");
  return data;
}

Status WriteFileAtomically(FileSystem* fs, const std::string& path, const std::string& data) {
  const std::string tmp = path + ".tmp";
  Status s = [&]() -> Status {
    VOXSTORE_ASSIGN_OR_RETURN(auto file, fs->NewWritableFile(tmp));
    VOXSTORE_RETURN_IF_ERROR(file->Append(data.data(), data.size()));
    VOXSTORE_RETURN_IF_ERROR(file->Sync());
    VOXSTORE_RETURN_IF_ERROR(file->Close());
    return fs->RenameFile(tmp, path);
  }();
  if (!s.ok()) {
    (void)fs->RemoveFile(tmp);  // best effort: a full disk gets its space back
    return s;
  }
  return fs->SyncDir(ParentDir(path));
}

}  // namespace voxstore
