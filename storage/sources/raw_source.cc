#include "storage/sources/raw_source.h"

#include <cctype>
#include <charconv>
#include <limits>

#include "storage/sources/stream_volume_source.h"

namespace voxstore {
namespace {

bool EndsWith(const std::string& s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Parses a positive decimal integer at text[*pos], advancing *pos.
bool ParseNumber(std::string_view text, size_t* pos, int64_t* value) {
  const char* begin = text.data() + *pos;
  auto [end, ec] = std::from_chars(begin, text.data() + text.size(), *value);
  if (ec != std::errc() || end == begin || *value <= 0) return false;
  *pos = static_cast<size_t>(end - text.data());
  return true;
}

// Parses "NXxNYxNZ_type" at name[pos] (just after an underscore).
std::optional<RawNameInfo> ParseShapeAt(std::string_view name, size_t pos) {
  RawNameInfo out{};
  int64_t* fields[3] = {&out.dims.x, &out.dims.y, &out.dims.z};
  for (int i = 0; i < 3; ++i) {
    if (!ParseNumber(name, &pos, fields[i])) return std::nullopt;
    const char separator = i < 2 ? 'x' : '_';
    if (pos >= name.size() || name[pos] != separator) return std::nullopt;
    ++pos;
  }
  size_t end = pos;
  while (end < name.size() && std::isalnum(static_cast<unsigned char>(name[end]))) ++end;
  if (end < name.size() && name[end] != '_' && name[end] != '.') return std::nullopt;
  const std::optional<ScalarType> type = ParseScalarType(name.substr(pos, end - pos));
  if (!type) return std::nullopt;
  out.type = *type;
  return out;
}

}  // namespace

std::optional<RawNameInfo> ParseRawFileName(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  const std::string_view name = std::string_view(path).substr(slash == std::string::npos ? 0 : slash + 1);
  for (size_t pos = name.find('_'); pos != std::string_view::npos; pos = name.find('_', pos + 1)) {
    if (std::optional<RawNameInfo> info = ParseShapeAt(name, pos + 1)) return info;
  }
  return std::nullopt;
}

Result<std::unique_ptr<VolumeSource>> OpenRawSource(FileSystem* fs, const std::string& path,
                                                    const RawLayout& layout) {
  const std::optional<RawNameInfo> from_name = ParseRawFileName(path);
  if ((!layout.dims || !layout.type) && !from_name) {
    return Status::InvalidArgument(path + ": " + (layout.dims ? "type" : "dims") +
                                   " unknown: give them or name the file name_NXxNYxNZ_type.raw "
                                   "(type uint8, uint16, int16 or float32)");
  }
  VolumeInfo info;
  info.dims = layout.dims ? *layout.dims : from_name->dims;
  info.type = layout.type ? *layout.type : from_name->type;
  info.spacing = layout.spacing;
  VOXSTORE_RETURN_IF_ERROR(ValidateDims(info.dims, path));
  if (layout.header_bytes > static_cast<uint64_t>(std::numeric_limits<int64_t>::max())) {
    return Status::InvalidArgument(path + ": header bytes " + std::to_string(layout.header_bytes) +
                                   " are too many");
  }

  DataLayout data;
  data.path = path;
  data.codec = EndsWith(path, ".zst") ? Codec::kZstd : EndsWith(path, ".gz") ? Codec::kGzip : Codec::kNone;
  data.skip_bytes = static_cast<int64_t>(layout.header_bytes);
  data.endian = layout.endian;
  data.exact_size = true;
  return OpenStreamVolume(fs, data, info, "raw");
}

}  // namespace voxstore
