#include "storage/sources/nrrd_source.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

#include "storage/sources/header_text.h"
#include "storage/sources/stream_volume_source.h"

namespace voxstore {
namespace {

struct NrrdFields {
  HeaderField<int64_t> dimension;
  HeaderField<ScalarType> type;
  HeaderField<std::vector<int64_t>> sizes;
  HeaderField<Codec> encoding;
  HeaderField<Endian> endian;
  HeaderField<std::vector<double>> spacings;
  HeaderField<std::vector<std::vector<double>>> directions;  // per axis; empty for a "none" axis
  HeaderField<std::vector<double>> space_origin;
  HeaderField<std::string> space;
  HeaderField<int64_t> byte_skip;
  HeaderField<std::string> data_file;
};

std::optional<ScalarType> ParseNrrdType(std::string_view name) {
  static constexpr std::pair<std::string_view, ScalarType> kSpellings[] = {
      {"uchar", ScalarType::kUint8},
      {"unsigned char", ScalarType::kUint8},
      {"uint8", ScalarType::kUint8},
      {"uint8_t", ScalarType::kUint8},
      {"short", ScalarType::kInt16},
      {"short int", ScalarType::kInt16},
      {"signed short", ScalarType::kInt16},
      {"signed short int", ScalarType::kInt16},
      {"int16", ScalarType::kInt16},
      {"int16_t", ScalarType::kInt16},
      {"ushort", ScalarType::kUint16},
      {"unsigned short", ScalarType::kUint16},
      {"unsigned short int", ScalarType::kUint16},
      {"uint16", ScalarType::kUint16},
      {"uint16_t", ScalarType::kUint16},
      {"float", ScalarType::kFloat32},
  };
  for (const auto& [spelling, type] : kSpellings) {
    if (name == spelling) return type;
  }
  return std::nullopt;
}

// "(1,0,0) (0,1,0) none" → the vectors' norms, NaN for "none"; nullopt when malformed.
// "(1,0,0) none (0,2,0)": one vector per axis, empty for "none".
std::optional<std::vector<std::vector<double>>> ParseVectors(std::string_view text) {
  std::vector<std::vector<double>> vectors;
  size_t i = 0;
  while (true) {
    while (i < text.size() && text[i] == ' ') ++i;
    if (i == text.size()) return vectors;
    if (text.substr(i, 4) == "none") {
      vectors.emplace_back();
      i += 4;
      continue;
    }
    if (text[i] != '(') return std::nullopt;
    const size_t close = text.find(')', i);
    if (close == std::string_view::npos) return std::nullopt;
    std::string inner(text.substr(i + 1, close - i - 1));
    for (char& c : inner) c = c == ',' ? ' ' : c;
    std::optional<std::vector<double>> v = ParseDoubleList(inner);
    if (!v || v->empty()) return std::nullopt;
    vectors.push_back(std::move(*v));
    i = close + 1;
  }
}

// The NRRD space's name as the three-letter axes voxstore reports ("RAS", "LPS", ...); other
// spaces (scanner-xyz, 3D-right-handed) keep their name.
std::string SpaceName(std::string_view space) {
  static constexpr std::pair<std::string_view, std::string_view> kAnatomical[] = {
      {"right-anterior-superior", "RAS"}, {"left-anterior-superior", "LAS"}, {"left-posterior-superior", "LPS"}};
  for (const auto& [name, axes] : kAnatomical) {
    if (space == name || space == axes) return std::string(axes);
  }
  return std::string(space);
}

Status ParseField(const std::string& path, int line, std::string_view name, std::string_view value,
                  NrrdFields* f) {
  auto ints = [&](HeaderField<std::vector<int64_t>>* out) {
    out->value = ParseIntList(value);
    out->line = line;
    return out->value ? Status::Ok()
                      : FieldError(path, line, name, "expected integers, got '" + std::string(value) + "'");
  };
  if (name == "dimension") return ParseIntField(path, line, name, value, &f->dimension);
  if (name == "sizes") return ints(&f->sizes);
  if (name == "byte skip") return ParseIntField(path, line, name, value, &f->byte_skip);
  if (name == "type") {
    f->type = {ParseNrrdType(value), line};
    if (!f->type.value) {
      return UnsupportedAt(
          path, line, "type '" + std::string(value) + "' is not supported (uchar, ushort, short or float)");
    }
  } else if (name == "encoding") {
    if (value == "raw") {
      f->encoding = {Codec::kNone, line};
    } else if (value == "gzip" || value == "gz") {
      f->encoding = {Codec::kGzip, line};
    } else {
      return UnsupportedAt(path, line,
                           "encoding '" + std::string(value) + "' is not supported (raw or gzip)");
    }
  } else if (name == "endian") {
    if (value != "little" && value != "big") return FieldError(path, line, name, "expected little or big");
    f->endian = {value == "big" ? Endian::kBig : Endian::kLittle, line};
  } else if (name == "spacings") {
    f->spacings = {ParseDoubleList(value), line};
    if (!f->spacings.value)
      return FieldError(path, line, name, "expected numbers, got '" + std::string(value) + "'");
  } else if (name == "space directions") {
    f->directions = {ParseVectors(value), line};
    if (!f->directions.value) return FieldError(path, line, name, "expected vectors like (1,0,0) or none");
  } else if (name == "space origin") {
    const auto origin = ParseVectors(value);
    if (!origin || origin->size() != 1 || origin->front().size() != 3) {
      return FieldError(path, line, name, "expected one vector of 3 numbers like (0,0,0)");
    }
    f->space_origin = {origin->front(), line};
  } else if (name == "space") {
    f->space = {SpaceName(value), line};
  } else if (name == "line skip") {
    if (ParseOneInt(value) != 0)
      return UnsupportedAt(path, line, "field 'line skip' other than 0 is not supported");
  } else if (name == "data file" || name == "datafile") {
    if (value == "LIST" || value.find('%') != std::string_view::npos) {
      return UnsupportedAt(path, line, "field 'data file': multi-file data is not supported");
    }
    if (value.empty()) return FieldError(path, line, name, "expected a file name");
    f->data_file = {std::string(value), line};
  }
  return Status::Ok();
}

// Keeps the last three entries of a per-axis list as x, y, z spacing.
Status SpatialSpacing(const std::string& path, const HeaderField<std::vector<double>>& field,
                      std::string_view name, int64_t dimension, std::array<double, 3>* spacing) {
  if (static_cast<int64_t>(field.value->size()) != dimension) {
    return FieldError(path, field.line, name, "expected " + std::to_string(dimension) + " entries");
  }
  for (int i = 0; i < 3; ++i) {
    const double s = (*field.value)[static_cast<size_t>(dimension - 3 + i)];
    if (!std::isfinite(s) || s <= 0)
      return FieldError(path, field.line, name, "expected positive spatial spacings");
    (*spacing)[static_cast<size_t>(i)] = s;
  }
  return Status::Ok();
}

// The spatial axes' directions (the last three axes; each a 3-vector that includes the spacing)
// and the origin as the voxel-to-world affine.
Result<WorldFrame> SpaceFrame(const std::string& path, const NrrdFields& f, int64_t dimension) {
  const auto& directions = *f.directions.value;
  WorldFrame frame;
  for (int axis = 0; axis < 3; ++axis) {
    const std::vector<double>& d = directions[static_cast<size_t>(dimension - 3 + axis)];
    if (d.size() != 3 || !std::all_of(d.begin(), d.end(), [](double c) { return std::isfinite(c); })) {
      return FieldError(path, f.directions.line, "space directions", "expected 3 finite numbers per spatial axis");
    }
    for (size_t row = 0; row < 3; ++row) frame.voxel_to_world[row * 4 + static_cast<size_t>(axis)] = d[row];
  }
  if (f.space_origin.value) {
    for (size_t row = 0; row < 3; ++row) frame.voxel_to_world[row * 4 + 3] = (*f.space_origin.value)[row];
  }
  frame.space = f.space.value.value_or("");
  return frame;
}

Result<std::unique_ptr<VolumeSource>> BuildSource(FileSystem* fs, const std::string& path,
                                                  const NrrdFields& f, int end_line, bool attached,
                                                  uint64_t data_offset) {
  if (!f.dimension.value) return MissingField(path, end_line, "dimension");
  const int64_t dimension = *f.dimension.value;
  if (dimension != 3 && dimension != 4) {
    return UnsupportedAt(path, f.dimension.line,
                         "dimension " + std::to_string(dimension) +
                             " is not supported (3, or 4 with a leading axis of size 1)");
  }
  if (!f.type.value) return MissingField(path, end_line, "type");
  if (!f.sizes.value) return MissingField(path, end_line, "sizes");
  if (!f.encoding.value) return MissingField(path, end_line, "encoding");
  const std::vector<int64_t>& sizes = *f.sizes.value;
  if (static_cast<int64_t>(sizes.size()) != dimension) {
    return FieldError(path, f.sizes.line, "sizes", "expected " + std::to_string(dimension) + " integers");
  }
  if (dimension == 4 && sizes[0] != 1) {
    return UnsupportedAt(
        path, f.sizes.line,
        "field 'sizes': a 4-D volume needs a leading axis of size 1, got " + std::to_string(sizes[0]));
  }
  VolumeInfo info;
  info.type = *f.type.value;
  info.dims = Dims{sizes[dimension - 3], sizes[dimension - 2], sizes[dimension - 1]};
  VOXSTORE_RETURN_IF_ERROR(
      ValidateDims(info.dims, path + ":" + std::to_string(f.sizes.line) + ": field 'sizes'"));
  if (f.directions.value) {
    HeaderField<std::vector<double>> norms{std::vector<double>{}, f.directions.line};
    for (const std::vector<double>& d : *f.directions.value) {
      norms.value->push_back(d.empty() ? std::nan("") : std::sqrt(std::inner_product(d.begin(), d.end(), d.begin(), 0.0)));
    }
    VOXSTORE_RETURN_IF_ERROR(SpatialSpacing(path, norms, "space directions", dimension, &info.spacing));
    VOXSTORE_ASSIGN_OR_RETURN(info.world, SpaceFrame(path, f, dimension));
  } else if (f.spacings.value) {
    VOXSTORE_RETURN_IF_ERROR(SpatialSpacing(path, f.spacings, "spacings", dimension, &info.spacing));
  }
  if (!f.endian.value && ScalarSize(info.type) > 1) return MissingField(path, end_line, "endian");

  DataLayout data;
  data.codec = *f.encoding.value;
  data.endian = f.endian.value.value_or(Endian::kLittle);
  data.skip_bytes = f.byte_skip.value.value_or(0);
  if (data.skip_bytes < -1) return FieldError(path, f.byte_skip.line, "byte skip", "expected -1 or more");
  if (data.skip_bytes == -1 && data.codec != Codec::kNone) {
    return FieldError(path, f.byte_skip.line, "byte skip", "-1 needs encoding raw");
  }
  if (f.data_file.value) {
    data.path = ResolveDataFile(path, *f.data_file.value);
  } else if (attached) {
    data.path = path;
    data.file_offset = data_offset;
  } else {
    return MissingField(path, end_line, "data file");
  }
  return OpenStreamVolume(fs, data, info, "nrrd");
}

}  // namespace

Result<std::unique_ptr<VolumeSource>> OpenNrrdSource(FileSystem* fs, const std::string& path) {
  VOXSTORE_ASSIGN_OR_RETURN(std::unique_ptr<ReadableFile> file, fs->NewReadableFile(path));
  HeaderLineReader reader(file.get());
  std::string line;
  VOXSTORE_ASSIGN_OR_RETURN(bool has_line, reader.Next(&line));
  if (!has_line || line.size() != 8 || line.compare(0, 4, "NRRD") != 0) {
    return Status::Corruption(path + ":1: expected the magic line NRRD000N");
  }
  NrrdFields fields;
  bool attached = false;  // a blank line ended the header: data may follow in this file
  while (true) {
    VOXSTORE_ASSIGN_OR_RETURN(has_line, reader.Next(&line));
    if (!has_line) break;
    if (line.empty()) {
      attached = true;
      break;
    }
    if (line[0] == '#') continue;
    const size_t colon = line.find(": ");
    const size_t key_value = line.find(":=");
    if (key_value != std::string::npos && (colon == std::string::npos || key_value < colon)) continue;
    if (colon == std::string::npos) {
      return Status::Corruption(path + ":" + std::to_string(reader.line_number()) +
                                ": expected 'field: value', got '" + line + "'");
    }
    VOXSTORE_RETURN_IF_ERROR(ParseField(path, reader.line_number(), std::string_view(line).substr(0, colon),
                                        TrimSpace(std::string_view(line).substr(colon + 2)), &fields));
  }
  return BuildSource(fs, path, fields, reader.line_number(), attached, reader.offset());
}

}  // namespace voxstore
