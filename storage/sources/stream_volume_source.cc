#include "storage/sources/stream_volume_source.h"

namespace voxstore {
namespace {

class StreamVolumeSource final : public VolumeSource {
 public:
  StreamVolumeSource(std::unique_ptr<DataStream> stream, const VolumeInfo& info, uint64_t data_offset,
                     Endian endian, bool exact_size, std::string description)
      : stream_(std::move(stream)),
        info_(info),
        data_offset_(data_offset),
        endian_(endian),
        exact_size_(exact_size),
        description_(std::move(description)) {}

  const VolumeInfo& info() const override { return info_; }

  Status ReadSlices(int64_t z_begin, int64_t z_count, void* out) override {
    VOXSTORE_RETURN_IF_ERROR(CheckSliceRange(info_, z_begin, z_count));
    const uint64_t slice_bytes = static_cast<uint64_t>(info_.SliceBytes());
    const uint64_t offset = data_offset_ + static_cast<uint64_t>(z_begin) * slice_bytes;
    VOXSTORE_RETURN_IF_ERROR(ReadSamples(stream_.get(), offset, info_.type, endian_,
                                         static_cast<size_t>(z_count * info_.dims.SliceVoxels()), out));
    if (exact_size_ && z_begin + z_count == info_.dims.z) {
      return stream_->ExpectEndAt(offset + static_cast<uint64_t>(z_count) * slice_bytes);
    }
    return Status::Ok();
  }

  std::string Describe() const override { return description_; }

 private:
  std::unique_ptr<DataStream> stream_;
  VolumeInfo info_;
  uint64_t data_offset_;  // decoded offset of the first sample
  Endian endian_;
  bool exact_size_;
  std::string description_;
};

}  // namespace

std::string ShapeString(const VolumeInfo& info) {
  return DimsToString(info.dims) + " " + std::string(ScalarTypeName(info.type));
}

Status CheckFileSize(const std::string& path, uint64_t size, uint64_t header_bytes, uint64_t data_bytes,
                     const std::string& shape, bool exact) {
  const uint64_t expected = header_bytes + data_bytes;
  if (exact ? size == expected : size >= expected) return Status::Ok();
  return Status::Corruption(path + ": size " + std::to_string(size) + " bytes, expected " +
                            (exact ? "" : "at least ") + std::to_string(expected) + " (" + shape + " + " +
                            std::to_string(header_bytes) + " header bytes)");
}

Status CheckSliceRange(const VolumeInfo& info, int64_t z_begin, int64_t z_count) {
  if (z_begin < 0 || z_count < 0 || z_begin > info.dims.z - z_count) {
    return Status::InvalidArgument("slices [" + std::to_string(z_begin) + ", " +
                                   std::to_string(z_begin + z_count) + ") outside the volume's z range [0, " +
                                   std::to_string(info.dims.z) + ")");
  }
  return Status::Ok();
}

Status ReadSamples(DataStream* stream, uint64_t offset, ScalarType type, Endian endian, size_t count,
                   void* out) {
  const size_t elem = ScalarSize(type);
  VOXSTORE_RETURN_IF_ERROR(stream->ReadAt(offset, out, count * elem));
  ToNativeEndian(out, count, elem, endian);
  return Status::Ok();
}

Result<std::unique_ptr<VolumeSource>> OpenStreamVolume(FileSystem* fs, const DataLayout& layout,
                                                       const VolumeInfo& info, const std::string& format) {
  const uint64_t data_bytes = static_cast<uint64_t>(info.TotalBytes());
  uint64_t skip = static_cast<uint64_t>(layout.skip_bytes);
  if (layout.codec == Codec::kNone) {
    VOXSTORE_ASSIGN_OR_RETURN(uint64_t size, fs->GetFileSize(layout.path));
    if (layout.skip_bytes < 0) {  // the samples are the file's last bytes
      VOXSTORE_RETURN_IF_ERROR(CheckFileSize(layout.path, size, layout.file_offset, data_bytes,
                                             ShapeString(info), /*exact=*/false));
      skip = size - layout.file_offset - data_bytes;
    } else {
      VOXSTORE_RETURN_IF_ERROR(CheckFileSize(layout.path, size, layout.file_offset + skip, data_bytes,
                                             ShapeString(info), layout.exact_size));
    }
  } else if (layout.skip_bytes < 0) {
    return Status::InvalidArgument(layout.path +
                                   ": data at the end of the file (skip -1) needs uncompressed data, not " +
                                   std::string(CodecName(layout.codec)));
  }
  VOXSTORE_ASSIGN_OR_RETURN(std::unique_ptr<DataStream> stream,
                            OpenDataStream(fs, layout.path, layout.file_offset, layout.codec));
  std::string description = format + " " + layout.path;
  if (layout.codec != Codec::kNone) description += " (" + std::string(CodecName(layout.codec)) + ")";
  return std::unique_ptr<VolumeSource>(new StreamVolumeSource(std::move(stream), info, skip, layout.endian,
                                                              layout.exact_size, std::move(description)));
}

}  // namespace voxstore
