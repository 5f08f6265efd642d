#include "storage/sources/nifti_source.h"

#include <nifti2_io.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>

#include "storage/sources/data_stream.h"
#include "storage/sources/rescaled_source.h"
#include "storage/sources/stream_volume_source.h"

namespace voxstore {
namespace {

// nifti_image::byteorder of big-endian data (MSB_FIRST in nifti1_io.h; nifti2_io.h has no name for it).
constexpr int kMsbFirst = 2;

struct NiftiImageFree {
  void operator()(nifti_image* nim) const { nifti_image_free(nim); }
};

std::optional<ScalarType> StoredType(int datatype) {
  switch (datatype) {
    case DT_UINT8:
      return ScalarType::kUint8;
    case DT_INT16:
      return ScalarType::kInt16;
    case DT_UINT16:
      return ScalarType::kUint16;
    case DT_FLOAT32:
      return ScalarType::kFloat32;
    default:
      return std::nullopt;
  }
}

double Spacing(double pixdim) {
  const double s = std::fabs(pixdim);
  return std::isfinite(s) && s > 0 ? s : 1.0;
}

bool EndsWith(const std::string& s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The file libnifti2 reads the header from: `path`, or for x.img (x.img.gz) the x.hdr (x.hdr.gz)
// beside it.
std::string HeaderPath(const std::string& path) {
  for (const char* img : {".img", ".img.gz"}) {
    if (EndsWith(path, img)) {
      return path.substr(0, path.size() - std::string_view(img).size()) +
             (EndsWith(img, ".gz") ? ".hdr.gz" : ".hdr");
    }
  }
  return path;
}

// dim[0], the rank (1 to 7, the standard says), checked before the library reads the header:
// libnifti2 3.0 trusts a NIfTI-2 header's dim[0] and indexes dim[1..dim[0]] with it, reading past
// the header for a large one; for a NIfTI-1 or Analyze header it prints its own message to stderr
// (besides ours) when neither byte order gives a valid rank.
Status CheckRank(FileSystem* fs, const std::string& header) {
  if (!fs->FileExists(header)) return Status::Ok();  // the library says what is missing
  const Codec codec = EndsWith(header, ".gz") ? Codec::kGzip : Codec::kNone;
  VOXSTORE_ASSIGN_OR_RETURN(std::unique_ptr<DataStream> stream, OpenDataStream(fs, header, 0, codec));
  int32_t sizeof_hdr = 0;
  if (!stream->ReadAt(0, &sizeof_hdr, sizeof sizeof_hdr).ok()) return Status::Ok();
  const auto bad = [&](const char* version, int64_t rank) {
    return Status::Corruption(header + ": " + version + " header: dim[0] = " + std::to_string(rank) +
                              ", expected 1 to 7");
  };
  const auto valid = [](int64_t rank) { return rank >= 1 && rank <= 7; };
  if (sizeof_hdr == 348 || sizeof_hdr == static_cast<int32_t>(__builtin_bswap32(348))) {
    uint16_t dim0 = 0;
    if (!stream->ReadAt(40, &dim0, sizeof dim0).ok()) return Status::Ok();  // too short: the library says so
    const int64_t native = static_cast<int16_t>(dim0),
                  swapped = static_cast<int16_t>(__builtin_bswap16(dim0));
    if (!valid(native) && !valid(swapped)) return bad("NIfTI-1", native);
    return Status::Ok();
  }
  if (sizeof_hdr != 540 && sizeof_hdr != static_cast<int32_t>(__builtin_bswap32(540))) return Status::Ok();
  uint64_t dim0 = 0;
  if (!stream->ReadAt(16, &dim0, sizeof dim0).ok()) {
    return Status::Corruption(header + ": NIfTI-2 header is truncated (expected 540 bytes)");
  }
  const int64_t rank = static_cast<int64_t>(sizeof_hdr == 540 ? dim0 : __builtin_bswap64(dim0));
  return valid(rank) ? Status::Ok() : bad("NIfTI-2", rank);
}

// The affine nibabel calls the image's: the sform where its code is set, else the qform; none
// (no world) when neither is.
std::optional<WorldFrame> WorldOf(const nifti_image& nim) {
  const nifti_dmat44* m = nim.sform_code > 0 ? &nim.sto_xyz : nim.qform_code > 0 ? &nim.qto_xyz : nullptr;
  if (m == nullptr) return std::nullopt;
  WorldFrame frame{.space = "RAS"};
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 4; ++col) frame.voxel_to_world[static_cast<size_t>(row * 4 + col)] = m->m[row][col];
  }
  return frame;
}

}  // namespace

Result<std::unique_ptr<VolumeSource>> OpenNiftiSource(FileSystem* fs, const std::string& path,
                                                      int64_t volume) {
  if (!fs->FileExists(path)) return Status::NotFound(path + ": no such file or directory");
  VOXSTORE_RETURN_IF_ERROR(CheckRank(fs, HeaderPath(path)));
  nifti_set_debug_level(0);  // the library's messages go to stderr; ours is the one line below
  std::unique_ptr<nifti_image, NiftiImageFree> nim(nifti_image_read(path.c_str(), /*read_data=*/0));
  if (!nim) {
    return Status::Corruption(
        path + ": expected a NIfTI-1, NIfTI-2 or Analyze header (with its .img beside a .hdr)");
  }
  const std::optional<ScalarType> stored = StoredType(nim->datatype);
  if (!stored) {
    return Status::Unsupported(path + ": datatype " + nifti_datatype_string(nim->datatype) + " (" +
                               std::to_string(nim->datatype) +
                               ") is not supported (UINT8, INT16, UINT16 or FLOAT32)");
  }
  const int64_t ndim = nim->dim[0];
  if (ndim < 3 || ndim > 7 || nim->nu > 1 || nim->nv > 1 || nim->nw > 1) {
    return Status::Unsupported(path + ": " + std::to_string(ndim) + "-D image (dim[0]) is not supported " +
                               "(3-D, or 4-D as a time series)");
  }
  const int64_t volumes = ndim >= 4 ? std::max<int64_t>(nim->nt, 1) : 1;
  if (volume < 0 || volume >= volumes) {
    return Status::InvalidArgument(path + ": volume " + std::to_string(volume) +
                                   " out of range; the file holds " + std::to_string(volumes) +
                                   (volumes == 1 ? " volume" : " volumes (dim[4])"));
  }
  VolumeInfo info;
  info.type = *stored;
  info.dims = Dims{nim->nx, nim->ny, nim->nz};
  VOXSTORE_RETURN_IF_ERROR(ValidateDims(info.dims, path + ": dim[1..3]"));
  info.spacing = {Spacing(nim->pixdim[1]), Spacing(nim->pixdim[2]), Spacing(nim->pixdim[3])};
  info.world = WorldOf(*nim);

  DataLayout data;
  data.path = nim->iname;
  data.codec = EndsWith(data.path, ".gz") ? Codec::kGzip : Codec::kNone;
  data.endian = nim->byteorder == kMsbFirst ? Endian::kBig : Endian::kLittle;
  const uint64_t volume_bytes = static_cast<uint64_t>(info.TotalBytes());
  data.skip_bytes = nim->iname_offset + volume * static_cast<int64_t>(volume_bytes);
  if (data.codec == Codec::kNone) {  // every volume must be there, not just the one asked for
    VOXSTORE_ASSIGN_OR_RETURN(uint64_t size, fs->GetFileSize(data.path));
    VOXSTORE_RETURN_IF_ERROR(
        CheckFileSize(data.path, size, static_cast<uint64_t>(nim->iname_offset),
                      volume_bytes * static_cast<uint64_t>(volumes),
                      ShapeString(info) + (volumes > 1 ? " x " + std::to_string(volumes) : ""),
                      /*exact=*/false));
  }
  VOXSTORE_ASSIGN_OR_RETURN(std::unique_ptr<VolumeSource> source, OpenStreamVolume(fs, data, info, "nifti"));
  std::string description = source->Describe();
  if (volumes > 1) description += " volume " + std::to_string(volume) + " of " + std::to_string(volumes);
  if (!IsRescaling(nim->scl_slope, nim->scl_inter)) return source;
  description += " scaled by " + std::to_string(nim->scl_slope) + ", " + std::to_string(nim->scl_inter);
  return NewRescaledSource(std::move(source), nim->scl_slope, nim->scl_inter, std::move(description));
}

}  // namespace voxstore
