// OpenVolumeSource (voxstore/volume_source.h): picks the format from the spec.
#include "storage/sources/metaimage_source.h"
#include "storage/sources/nrrd_source.h"
#include "storage/sources/raw_source.h"
#include "storage/sources/slice_stack_source.h"
#include "voxstore/volume_source.h"
#ifdef VOXSTORE_HAVE_NIFTI
#include "storage/sources/nifti_source.h"
#endif
#ifdef VOXSTORE_HAVE_HDF5
#include "storage/sources/hdf5_source.h"
#endif
#ifdef VOXSTORE_HAVE_TIFF
#include "storage/sources/tiff_source.h"
#endif
#ifdef VOXSTORE_HAVE_GDCM
#include "storage/sources/dicom_series_source.h"
#endif

namespace voxstore {
namespace {

bool HasExtension(const std::string& path, std::string_view ext) {
  return path.size() >= ext.size() && path.compare(path.size() - ext.size(), ext.size(), ext) == 0;
}

// A DICOM media's index file, by the name the standard gives it.
bool IsDicomDir(const std::string& path) { return path == "DICOMDIR" || HasExtension(path, "/DICOMDIR"); }

// A format this build left out: names the file and the package that brings it.
[[maybe_unused]] Status NotBuilt(const std::string& path, const std::string& format,
                                 const std::string& package) {
  return Status::Unsupported(path + ": " + format + " input needs a build with " + package);
}

Result<std::unique_ptr<VolumeSource>> OpenNifti(FileSystem* fs, const SourceSpec& spec) {
#ifdef VOXSTORE_HAVE_NIFTI
  return OpenNiftiSource(fs, spec.path, spec.volume);
#else
  (void)fs;
  return NotBuilt(spec.path, "NIfTI", "libnifti2-dev");
#endif
}

Result<std::unique_ptr<VolumeSource>> OpenHdf5(const SourceSpec& spec) {
#ifdef VOXSTORE_HAVE_HDF5
  return OpenHdf5Source(spec.path, spec.dataset, spec.time_axis, spec.volume, spec.reader_memory);
#else
  return NotBuilt(spec.path, "HDF5", "libhdf5-dev");
#endif
}

bool IsTiffName(const std::string& name) {
  return HasExtension(name, ".tif") || HasExtension(name, ".tiff") || HasExtension(name, ".btf") ||
         HasExtension(name, ".tf8");
}

// A TIFF file, or with a slice pattern a directory of TIFF files.
Result<std::unique_ptr<VolumeSource>> OpenTiff(FileSystem* fs, const SourceSpec& spec) {
#ifdef VOXSTORE_HAVE_TIFF
  if (!spec.slice_pattern.empty()) return OpenTiffSliceSource(fs, spec.path, spec.slice_pattern);
  return OpenTiffSource(fs, spec.path);
#else
  (void)fs;
  return NotBuilt(spec.path, "TIFF", "libtiff-dev (4.5 or later)");
#endif
}

// A directory without a slice pattern, or a DICOMDIR: a DICOM series.
Result<std::unique_ptr<VolumeSource>> OpenDicom(const SourceSpec& spec) {
#ifdef VOXSTORE_HAVE_GDCM
  return OpenDicomSeriesSource(spec.path, spec.series);
#else
  return Status::InvalidArgument(spec.path + ": is a directory; a slice stack needs a slice pattern (e.g. " +
                                 "CThead.%d), a DICOM series a build with libgdcm-dev");
#endif
}

}  // namespace

Result<std::unique_ptr<VolumeSource>> OpenVolumeSource(FileSystem* fs, const SourceSpec& spec) {
  if (!spec.slice_pattern.empty()) {
    if (IsTiffName(spec.slice_pattern)) return OpenTiff(fs, spec);
    return OpenSliceStackSource(fs, spec.path, spec.slice_pattern, spec.raw);
  }
  if (!fs->FileExists(spec.path)) return Status::NotFound(spec.path + ": no such file or directory");
  if (fs->IsDirectory(spec.path) || IsDicomDir(spec.path)) return OpenDicom(spec);
  if (HasExtension(spec.path, ".nrrd") || HasExtension(spec.path, ".nhdr"))
    return OpenNrrdSource(fs, spec.path);
  if (HasExtension(spec.path, ".mhd") || HasExtension(spec.path, ".mha"))
    return OpenMetaImageSource(fs, spec.path);
  if (HasExtension(spec.path, ".nii") || HasExtension(spec.path, ".nii.gz") ||
      HasExtension(spec.path, ".hdr") || HasExtension(spec.path, ".hdr.gz") ||
      HasExtension(spec.path, ".img"))
    return OpenNifti(fs, spec);
  if (HasExtension(spec.path, ".h5") || HasExtension(spec.path, ".hdf5") || HasExtension(spec.path, ".he5"))
    return OpenHdf5(spec);
  if (IsTiffName(spec.path)) return OpenTiff(fs, spec);
  return OpenRawSource(fs, spec.path, spec.raw);
}

}  // namespace voxstore
