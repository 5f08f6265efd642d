// StreamVolumeSource: the VolumeSource behind every single-file format (raw, NRRD, MetaImage). The
// format's parser decides where the samples are (file, codec, offsets, byte order); this class
// streams z-slabs out of that DataStream, converting to native byte order. Also the helpers the
// slice-stack source shares: sample reads with byte-order conversion, file-size and z-range checks.
//
// Internal to storage/sources. A StreamVolumeSource owns its DataStream. Not thread-safe.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "storage/base/endian.h"
#include "voxstore/status.h"
#include "voxstore/volume_info.h"
#include "voxstore/file_system.h"
#include "storage/sources/data_stream.h"
#include "voxstore/volume_source.h"

namespace voxstore {

// Where the samples of a volume lie.
struct DataLayout {
  std::string path;  // the file holding the samples
  Codec codec = Codec::kNone;
  uint64_t file_offset = 0;  // where the data section (for a codec: the compressed stream) starts
  // Bytes between the start of the (decoded) data section and the first sample; -1 means the samples
  // are the last bytes of the file (uncompressed data only).
  int64_t skip_bytes = 0;
  Endian endian = Endian::kLittle;
  // The data must end right after the last sample (headerless raw files); otherwise trailing bytes
  // are allowed.
  bool exact_size = false;
};

// Opens layout.path, checks that an uncompressed file is large enough (exactly the right size when
// exact_size), and returns a source whose Describe() is `format + " " + path` plus " (codec)" when
// compressed.
Result<std::unique_ptr<VolumeSource>> OpenStreamVolume(FileSystem* fs, const DataLayout& layout,
                                                       const VolumeInfo& info, const std::string& format);

// Reads `count` samples of `type`, stored in `endian` order at `offset` of `stream`, into out as
// native-endian samples.
Status ReadSamples(DataStream* stream, uint64_t offset, ScalarType type, Endian endian, size_t count,
                   void* out);

// "<path>: size N bytes, expected [at least ]M (<shape> + H header bytes)" unless the size fits.
// `shape` describes the samples, e.g. "8x8x8 uint16".
Status CheckFileSize(const std::string& path, uint64_t size, uint64_t header_bytes, uint64_t data_bytes,
                     const std::string& shape, bool exact);

// InvalidArgument unless [z_begin, z_begin + z_count) lies inside the volume.
Status CheckSliceRange(const VolumeInfo& info, int64_t z_begin, int64_t z_count);

// "256x256x99 uint8".
std::string ShapeString(const VolumeInfo& info);

}  // namespace voxstore
