#include "storage/sources/slice_stack_source.h"

#include <algorithm>
#include <optional>
#include <utility>
#include <vector>

#include "storage/sources/data_stream.h"
#include "storage/sources/number_pattern.h"
#include "storage/sources/stream_volume_source.h"

namespace voxstore {
namespace {

// A slice's name is one file name inside the stack's directory.
Result<NumberPattern> ParseSlicePattern(const std::string& pattern) {
  VOXSTORE_ASSIGN_OR_RETURN(NumberPattern parsed, ParseNumberPattern(pattern, "slice pattern", "CThead.%d"));
  if (parsed.prefix.find('/') != std::string::npos || parsed.suffix.find('/') != std::string::npos) {
    return Status::InvalidArgument("slice pattern '" + pattern +
                                   "': names files inside the --input directory (no '/')");
  }
  return parsed;
}

class SliceStackSource final : public VolumeSource {
 public:
  SliceStackSource(FileSystem* fs, std::vector<std::string> paths, const VolumeInfo& info,
                   const RawLayout& layout, std::string description)
      : fs_(fs),
        paths_(std::move(paths)),
        info_(info),
        layout_(layout),
        description_(std::move(description)) {}

  const VolumeInfo& info() const override { return info_; }

  Status ReadSlices(int64_t z_begin, int64_t z_count, void* out) override {
    VOXSTORE_RETURN_IF_ERROR(CheckSliceRange(info_, z_begin, z_count));
    auto* dst = static_cast<char*>(out);
    for (int64_t z = z_begin; z < z_begin + z_count; ++z, dst += info_.SliceBytes()) {
      const std::string& path = paths_[static_cast<size_t>(z)];
      VOXSTORE_ASSIGN_OR_RETURN(std::unique_ptr<DataStream> slice,
                                OpenDataStream(fs_, path, 0, Codec::kNone));
      VOXSTORE_RETURN_IF_ERROR(ReadSamples(slice.get(), layout_.header_bytes, info_.type, layout_.endian,
                                           static_cast<size_t>(info_.dims.SliceVoxels()), dst));
    }
    return Status::Ok();
  }

  std::string Describe() const override { return description_; }

 private:
  FileSystem* fs_;
  std::vector<std::string> paths_;  // slice files in z order
  VolumeInfo info_;
  RawLayout layout_;
  std::string description_;
};

}  // namespace

Result<std::vector<std::string>> FindSliceFiles(FileSystem* fs, const std::string& dir,
                                                const std::string& pattern) {
  VOXSTORE_ASSIGN_OR_RETURN(NumberPattern parsed, ParseSlicePattern(pattern));
  VOXSTORE_ASSIGN_OR_RETURN(std::vector<std::string> names, fs->ListDir(dir));
  std::vector<std::pair<int64_t, std::string>> numbered;
  for (const std::string& name : names) {
    if (std::optional<int64_t> n = parsed.Match(name)) numbered.emplace_back(*n, JoinPath(dir, name));
  }
  if (numbered.empty())
    return Status::NotFound(dir + ": no file matches the slice pattern '" + pattern + "'");
  std::sort(numbered.begin(), numbered.end());
  std::vector<std::string> paths;
  for (auto& [n, path] : numbered) paths.push_back(std::move(path));
  return paths;
}

Result<std::unique_ptr<VolumeSource>> OpenSliceStackSource(FileSystem* fs, const std::string& dir,
                                                           const std::string& pattern,
                                                           const RawLayout& layout) {
  VOXSTORE_RETURN_IF_ERROR(ParseSlicePattern(pattern).status());
  if (!layout.dims || !layout.type) {
    return Status::InvalidArgument(dir + ": a slice stack needs the slice dims (x, y) and the sample type");
  }
  VOXSTORE_ASSIGN_OR_RETURN(std::vector<std::string> slices, FindSliceFiles(fs, dir, pattern));

  VolumeInfo info;
  info.dims = Dims{layout.dims->x, layout.dims->y, static_cast<int64_t>(slices.size())};
  info.type = layout.type.value();
  info.spacing = layout.spacing;
  if (layout.dims->z != 0 && layout.dims->z != info.dims.z) {
    return Status::InvalidArgument(dir + ": dims give " + std::to_string(layout.dims->z) +
                                   " slices, the pattern '" + pattern + "' matches " +
                                   std::to_string(info.dims.z));
  }
  VOXSTORE_RETURN_IF_ERROR(ValidateDims(info.dims, dir + "/" + pattern));
  const std::string slice_shape = std::to_string(info.dims.x) + "x" + std::to_string(info.dims.y) + " " +
                                  std::string(ScalarTypeName(info.type));
  std::vector<std::string> paths;
  for (std::string& path : slices) {
    VOXSTORE_ASSIGN_OR_RETURN(uint64_t size, fs->GetFileSize(path));
    VOXSTORE_RETURN_IF_ERROR(CheckFileSize(path, size, layout.header_bytes,
                                           static_cast<uint64_t>(info.SliceBytes()), slice_shape,
                                           /*exact=*/true));
    paths.push_back(std::move(path));
  }
  std::string description =
      "slice stack " + JoinPath(dir, pattern) + " (" + std::to_string(paths.size()) + " slices)";
  return std::unique_ptr<VolumeSource>(
      new SliceStackSource(fs, std::move(paths), info, layout, std::move(description)));
}

}  // namespace voxstore
