#include "storage/sources/slice_stack_source.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <optional>
#include <utility>
#include <vector>

#include "storage/sources/data_stream.h"
#include "storage/sources/stream_volume_source.h"

namespace voxstore {
namespace {

// A printf pattern with one conversion: prefix, %[0][width](d|i|u), suffix ("%%" is a literal '%').
struct SlicePattern {
  std::string prefix;
  std::string suffix;
  size_t width = 0;
  bool zero_pad = false;

  std::string Format(int64_t n) const {
    std::string digits = std::to_string(n);
    if (digits.size() < width) digits.insert(0, width - digits.size(), zero_pad ? '0' : ' ');
    return prefix + digits + suffix;
  }

  // The number whose formatting is `name`, if any.
  std::optional<int64_t> Match(const std::string& name) const {
    if (name.size() <= prefix.size() + suffix.size() || name.compare(0, prefix.size(), prefix) != 0 ||
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) {
      return std::nullopt;
    }
    std::string_view middle(name.data() + prefix.size(), name.size() - prefix.size() - suffix.size());
    while (!middle.empty() && middle.front() == ' ') middle.remove_prefix(1);
    int64_t n = 0;
    auto [end, ec] = std::from_chars(middle.data(), middle.data() + middle.size(), n);
    if (ec != std::errc() || end != middle.data() + middle.size() || n < 0 || Format(n) != name)
      return std::nullopt;
    return n;
  }
};

Result<SlicePattern> ParseSlicePattern(const std::string& pattern) {
  const auto bad = [&] {
    return Status::InvalidArgument("slice pattern '" + pattern +
                                   "': expected one integer conversion such as %d or %03d (e.g. CThead.%d)");
  };
  SlicePattern out;
  bool seen = false;
  for (size_t i = 0; i < pattern.size(); ++i) {
    std::string& text = seen ? out.suffix : out.prefix;
    if (pattern[i] != '%') {
      text += pattern[i];
      continue;
    }
    if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
      text += '%';
      ++i;
      continue;
    }
    if (seen) return bad();
    seen = true;
    ++i;
    if (i < pattern.size() && pattern[i] == '0') {
      out.zero_pad = true;
      ++i;
    }
    while (i < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[i]))) {
      out.width = out.width * 10 + static_cast<size_t>(pattern[i] - '0');
      if (out.width > 32) return bad();
      ++i;
    }
    if (i == pattern.size() || (pattern[i] != 'd' && pattern[i] != 'i' && pattern[i] != 'u')) return bad();
  }
  if (!seen || out.prefix.find('/') != std::string::npos || out.suffix.find('/') != std::string::npos)
    return bad();
  return out;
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

Result<std::unique_ptr<VolumeSource>> OpenSliceStackSource(FileSystem* fs, const std::string& dir,
                                                           const std::string& pattern,
                                                           const RawLayout& layout) {
  VOXSTORE_ASSIGN_OR_RETURN(SlicePattern parsed, ParseSlicePattern(pattern));
  if (!layout.dims || !layout.type) {
    return Status::InvalidArgument(dir + ": a slice stack needs the slice dims (x, y) and the sample type");
  }
  VOXSTORE_ASSIGN_OR_RETURN(std::vector<std::string> names, fs->ListDir(dir));
  std::vector<std::pair<int64_t, std::string>> slices;
  for (const std::string& name : names) {
    if (std::optional<int64_t> n = parsed.Match(name)) slices.emplace_back(*n, JoinPath(dir, name));
  }
  if (slices.empty()) return Status::NotFound(dir + ": no file matches the slice pattern '" + pattern + "'");
  std::sort(slices.begin(), slices.end());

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
  for (auto& [n, path] : slices) {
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
