#include "tools/raw_volume_output.h"

#include <algorithm>
#include <sstream>
#include <vector>

#include "storage/base/endian.h"

namespace voxstore::tools {
namespace {

constexpr int64_t kSlabBytes = int64_t{64} << 20;  // read and written this much at a time

std::string NrrdTypeName(ScalarType type) {
  return type == ScalarType::kFloat32 ? "float" : std::string(ScalarTypeName(type));
}

}  // namespace

std::string BaseName(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::string NrrdHeader(const VolumeSource& source, const std::string& data_file) {
  const VolumeInfo& info = source.info();
  std::ostringstream spacing;
  spacing.precision(17);
  spacing << info.spacing[0] << " " << info.spacing[1] << " " << info.spacing[2];
  return "NRRD0004\n# " + source.Describe() + "\ntype: " + NrrdTypeName(info.type) +
         "\ndimension: 3\nsizes: " + std::to_string(info.dims.x) + " " + std::to_string(info.dims.y) + " " +
         std::to_string(info.dims.z) + "\nendian: little\nencoding: raw\nspacings: " + spacing.str() +
         "\ndata file: " + data_file + "\n";
}

Status WriteRawVolume(FileSystem* fs, VolumeSource* source, const std::string& path, Progress* progress) {
  const VolumeInfo& info = source->info();
  const std::string tmp = path + ".tmp";
  auto write = [&]() -> Status {
    VOXSTORE_ASSIGN_OR_RETURN(auto file, fs->NewWritableFile(tmp));
    const int64_t slab = std::clamp<int64_t>(kSlabBytes / info.SliceBytes(), 1, info.dims.z);
    std::vector<char> buffer(static_cast<size_t>(slab * info.SliceBytes()));
    progress->Start(static_cast<uint64_t>(info.TotalBytes()));
    for (int64_t z = 0; z < info.dims.z; z += slab) {
      const int64_t count = std::min(slab, info.dims.z - z);
      const size_t bytes = static_cast<size_t>(count * info.SliceBytes());
      VOXSTORE_RETURN_IF_ERROR(source->ReadSlices(z, count, buffer.data()));
      const size_t sample = ScalarSize(info.type);
      if (kNativeEndian != Endian::kLittle) SwapBytesInPlace(buffer.data(), bytes / sample, sample);
      VOXSTORE_RETURN_IF_ERROR(file->Append(buffer.data(), bytes));
      progress->Advance(bytes);
      if (progress->Cancelled()) return Status::Cancelled(path + ": writing cancelled");
    }
    VOXSTORE_RETURN_IF_ERROR(file->Sync());
    VOXSTORE_RETURN_IF_ERROR(file->Close());
    VOXSTORE_RETURN_IF_ERROR(fs->RenameFile(tmp, path));
    return fs->SyncDir(ParentDir(path));
  };
  const Status status = write();
  if (!status.ok() && fs->FileExists(tmp)) {
    (void)fs->RemoveFile(tmp);  // best effort: the error that stopped the write is what matters
  }
  return status;
}

}  // namespace voxstore::tools
