// VolumeSource: one streaming interface over every volume format (raw, NRRD, MetaImage, slice
// stacks, procedural generators). A source hands out z-slabs, so a volume larger than memory is
// never loaded whole.
//
// Owned by the caller; not thread-safe (one reader at a time). Sequential slabs in increasing z
// are the fast path; sources whose encoding is a stream (gzip, zlib, zstd) restart from the
// beginning when asked to go back.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "voxstore/status.h"
#include "voxstore/volume_info.h"
#include "voxstore/file_system.h"

namespace voxstore {

class VolumeSource {
 public:
  virtual ~VolumeSource() = default;
  virtual const VolumeInfo& info() const = 0;
  // Reads slices [z_begin, z_begin + z_count) into `out` (z_count × info().SliceBytes() bytes):
  // native-endian samples of info().type, x fastest then y. REQUIRES: the range lies inside the volume.
  virtual Status ReadSlices(int64_t z_begin, int64_t z_count, void* out) = 0;
  // A one-line description for `info` and error messages, e.g. "nrrd head.nhdr (gzip)".
  virtual std::string Describe() const = 0;
  // Memory the source holds for reading, beyond the caller's buffers (HDF5's chunk cache): an
  // ingest counts it in its memory budget. 0 for the readers whose state is a few buffers.
  virtual uint64_t MemoryBytes() const { return 0; }
};

// How to interpret headerless data (raw files and slice-stack slices).
struct RawLayout {
  std::optional<Dims> dims;        // slice stacks use x, y; z comes from the file count
  std::optional<ScalarType> type;
  Endian endian = Endian::kLittle;
  uint64_t header_bytes = 0;       // bytes to skip at the start of each file
  std::array<double, 3> spacing = {1.0, 1.0, 1.0};
};

// What the user named on the command line.
struct SourceSpec {
  // A file (.raw, .raw.zst, .nrrd, .nhdr, .mhd, .mha, .nii, .nii.gz, .hdr, .h5, .tif, DICOMDIR), or a
  // directory: a slice stack (with slice_pattern) or a DICOM series.
  std::string path;
  // For slice stacks: printf-style pattern of the slice names inside `path`, e.g. "CThead.%d".
  std::string slice_pattern;
  RawLayout raw;
  // For 4-D files (NIfTI, HDF5 with time_axis): which volume (time step) to read, from 0.
  int64_t volume = 0;
  // For HDF5: the dataset's path inside the file, e.g. "/scan/density" (required).
  std::string dataset;
  // For 4-D HDF5 datasets: the axis (0-3, in the file's C order) that is time; the other three are
  // z, y, x in that order. Ignored for 3-D datasets.
  int time_axis = 0;
  // For a DICOM directory holding several series: the SeriesInstanceUID to read (the error lists them).
  std::string series;
  // The most memory the reader may hold for decoding (HDF5's chunk cache of one layer of chunks;
  // smaller, thin slabs decode a chunk more than once); 0: the reader's own cap (512 MiB).
  uint64_t reader_memory = 0;
};

// The reader's share of an ingest's memory budget: what the CLI and Python set reader_memory to.
inline constexpr uint64_t ReaderMemoryOfIngestBudget(uint64_t ingest_budget) { return ingest_budget / 4; }

// Opens the source the spec names, chosen by the file name's extension (.nrrd/.nhdr → NRRD,
// .mhd/.mha → MetaImage, .nii/.nii.gz/.hdr/.img → NIfTI, .h5/.hdf5/.he5 → HDF5,
// .tif/.tiff/.btf/.tf8 → TIFF stack, a pattern → slice stack, a directory without one → DICOM
// series, anything else → raw; a format this build left out is refused as kUnsupported). Raw files need dims and
// type, given in `raw` or encoded in the name as "_NXxNYxNZ_type" (the shared data's convention).
// Errors are one line naming the file and what was expected.
Result<std::unique_ptr<VolumeSource>> OpenVolumeSource(FileSystem* fs, const SourceSpec& spec);

// A source over samples the caller already holds in memory (a numpy array, a mapped file):
// info.TotalBytes() bytes of native-endian info.type samples, x fastest, then y, then z. They are
// read in place, each ReadSlices copying only the slices asked for. The memory is borrowed: it must
// stay valid and unchanged while the source is used. ReadSlices outside the volume is
// kInvalidArgument. `description` is what Describe() returns.
std::unique_ptr<VolumeSource> NewBorrowedVolumeSource(const VolumeInfo& info, const void* samples,
                                                      std::string description);

}  // namespace voxstore
