#include "storage/sources/metaimage_source.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <vector>

#include "storage/sources/header_text.h"
#include "storage/sources/stream_volume_source.h"

namespace voxstore {
namespace {

struct MetaFields {
  HeaderField<int64_t> ndims;
  HeaderField<std::vector<int64_t>> dim_size;
  HeaderField<ScalarType> type;
  HeaderField<std::vector<double>> spacing;
  HeaderField<bool> big_endian;
  HeaderField<bool> compressed;
  HeaderField<int64_t> header_size;
  HeaderField<std::string> data_file;
  HeaderField<std::vector<double>> offset;     // Offset, Position or Origin: voxel 0 in the world
  HeaderField<std::vector<double>> direction;  // TransformMatrix, Rotation or Orientation
};

std::optional<ScalarType> ParseElementType(std::string_view name) {
  if (name == "MET_UCHAR") return ScalarType::kUint8;
  if (name == "MET_USHORT") return ScalarType::kUint16;
  if (name == "MET_SHORT") return ScalarType::kInt16;
  if (name == "MET_FLOAT") return ScalarType::kFloat32;
  return std::nullopt;
}

std::optional<bool> ParseBool(std::string_view text) {
  if (text == "True" || text == "true" || text == "TRUE" || text == "1") return true;
  if (text == "False" || text == "false" || text == "FALSE" || text == "0") return false;
  return std::nullopt;
}

Status ParseField(const std::string& path, int line, std::string_view name, std::string_view value,
                  MetaFields* f) {
  auto boolean = [&](HeaderField<bool>* out) {
    *out = {ParseBool(value), line};
    return out->value
               ? Status::Ok()
               : FieldError(path, line, name, "expected True or False, got '" + std::string(value) + "'");
  };
  if (name == "NDims") {
    VOXSTORE_RETURN_IF_ERROR(ParseIntField(path, line, name, value, &f->ndims));
    if (*f->ndims.value != 3)
      return UnsupportedAt(path, line, "NDims " + std::string(value) + " is not supported (3)");
    return Status::Ok();
  }
  if (name == "HeaderSize") return ParseIntField(path, line, name, value, &f->header_size);
  if (name == "BinaryDataByteOrderMSB" || name == "ElementByteOrderMSB") return boolean(&f->big_endian);
  if (name == "CompressedData") return boolean(&f->compressed);
  auto finite_list = [&](size_t count, HeaderField<std::vector<double>>* out) {
    *out = {ParseDoubleList(value), line};
    const bool ok = out->value && out->value->size() == count &&
                    std::all_of(out->value->begin(), out->value->end(), [](double v) { return std::isfinite(v); });
    return ok ? Status::Ok() : FieldError(path, line, name, "expected " + std::to_string(count) + " finite numbers");
  };
  if (name == "Offset" || name == "Position" || name == "Origin") return finite_list(3, &f->offset);
  if (name == "TransformMatrix" || name == "Rotation" || name == "Orientation") return finite_list(9, &f->direction);
  if (name == "DimSize") {
    f->dim_size = {ParseIntList(value), line};
    if (!f->dim_size.value || f->dim_size.value->size() != 3)
      return FieldError(path, line, name, "expected 3 integers");
  } else if (name == "ElementSpacing") {
    f->spacing = {ParseDoubleList(value), line};
    if (!f->spacing.value || f->spacing.value->size() != 3)
      return FieldError(path, line, name, "expected 3 numbers");
    for (double s : *f->spacing.value) {
      if (!std::isfinite(s) || s <= 0) return FieldError(path, line, name, "expected positive spacings");
    }
  } else if (name == "ElementType") {
    f->type = {ParseElementType(value), line};
    if (!f->type.value) {
      return UnsupportedAt(path, line,
                           "ElementType '" + std::string(value) +
                               "' is not supported (MET_UCHAR, MET_USHORT, MET_SHORT or MET_FLOAT)");
    }
  } else if (name == "ObjectType") {
    if (value != "Image")
      return UnsupportedAt(path, line, "ObjectType '" + std::string(value) + "' is not supported (Image)");
  } else if (name == "BinaryData") {
    if (ParseBool(value) != true)
      return UnsupportedAt(path, line, "BinaryData '" + std::string(value) + "' is not supported (True)");
  } else if (name == "ElementNumberOfChannels") {
    if (value != "1")
      return UnsupportedAt(path, line,
                           "ElementNumberOfChannels '" + std::string(value) + "' is not supported (1)");
  } else if (name == "ElementDataFile") {
    if (value.empty()) return FieldError(path, line, name, "expected LOCAL or a file name");
    if (value.substr(0, 4) == "LIST" || value.find('%') != std::string_view::npos) {
      return UnsupportedAt(path, line,
                           "ElementDataFile '" + std::string(value) + "': multi-file data is not supported");
    }
    f->data_file = {std::string(value), line};
  }
  return Status::Ok();
}

// MetaIO's placement, as ITK reads it: the k-th triple of TransformMatrix is axis k's direction in
// ITK's physical space (LPS), scaled by axis k's spacing; Offset is voxel 0's position. A header
// with neither places nothing.
std::optional<WorldFrame> MetaWorldFrame(const MetaFields& f, const std::array<double, 3>& spacing) {
  if (!f.offset.value && !f.direction.value) return std::nullopt;
  WorldFrame frame;
  frame.space = "LPS";
  for (size_t axis = 0; axis < 3; ++axis) {
    for (size_t row = 0; row < 3; ++row) {
      const double d = f.direction.value ? (*f.direction.value)[axis * 3 + row] : (axis == row ? 1.0 : 0.0);
      frame.voxel_to_world[row * 4 + axis] = d * spacing[axis];
    }
  }
  if (f.offset.value) {
    for (size_t row = 0; row < 3; ++row) frame.voxel_to_world[row * 4 + 3] = (*f.offset.value)[row];
  }
  return frame;
}

Result<std::unique_ptr<VolumeSource>> BuildSource(FileSystem* fs, const std::string& path,
                                                  const MetaFields& f, int end_line, uint64_t header_end) {
  if (!f.data_file.value) return MissingField(path, end_line, "ElementDataFile");
  if (!f.ndims.value) return MissingField(path, end_line, "NDims");
  if (!f.dim_size.value) return MissingField(path, end_line, "DimSize");
  if (!f.type.value) return MissingField(path, end_line, "ElementType");
  VolumeInfo info;
  const std::vector<int64_t>& d = *f.dim_size.value;
  info.dims = Dims{d[0], d[1], d[2]};
  VOXSTORE_RETURN_IF_ERROR(
      ValidateDims(info.dims, path + ":" + std::to_string(f.dim_size.line) + ": field 'DimSize'"));
  info.type = *f.type.value;
  if (f.spacing.value) info.spacing = {(*f.spacing.value)[0], (*f.spacing.value)[1], (*f.spacing.value)[2]};
  info.world = MetaWorldFrame(f, info.spacing);

  DataLayout data;
  const bool local = *f.data_file.value == "LOCAL";
  data.path = local ? path : ResolveDataFile(path, *f.data_file.value);
  data.file_offset = local ? header_end : 0;
  data.codec = f.compressed.value.value_or(false) ? Codec::kZlib : Codec::kNone;
  data.endian = f.big_endian.value.value_or(false) ? Endian::kBig : Endian::kLittle;
  const int64_t header_size = f.header_size.value.value_or(0);
  if (header_size < -1) return FieldError(path, f.header_size.line, "HeaderSize", "expected -1 or more");
  if (header_size == -1) {
    if (data.codec != Codec::kNone)
      return FieldError(path, f.header_size.line, "HeaderSize", "-1 needs uncompressed data");
    data.skip_bytes = -1;
  } else {
    data.file_offset += static_cast<uint64_t>(header_size);  // MetaIO skips these bytes before decoding
  }
  return OpenStreamVolume(fs, data, info, "metaimage");
}

}  // namespace

Result<std::unique_ptr<VolumeSource>> OpenMetaImageSource(FileSystem* fs, const std::string& path) {
  VOXSTORE_ASSIGN_OR_RETURN(std::unique_ptr<ReadableFile> file, fs->NewReadableFile(path));
  HeaderLineReader reader(file.get());
  MetaFields fields;
  std::string line;
  while (!fields.data_file.value) {  // ElementDataFile is the header's last field
    VOXSTORE_ASSIGN_OR_RETURN(bool has_line, reader.Next(&line));
    if (!has_line) break;
    const std::string_view text = TrimSpace(line);
    if (text.empty()) continue;
    const size_t equals = text.find('=');
    if (equals == std::string_view::npos) {
      return Status::Corruption(path + ":" + std::to_string(reader.line_number()) +
                                ": expected 'Key = Value', got '" + std::string(text) + "'");
    }
    VOXSTORE_RETURN_IF_ERROR(ParseField(path, reader.line_number(), TrimSpace(text.substr(0, equals)),
                                        TrimSpace(text.substr(equals + 1)), &fields));
  }
  return BuildSource(fs, path, fields, reader.line_number(), reader.offset());
}

}  // namespace voxstore
