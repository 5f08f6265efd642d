// OpenVolumeSource (storage/volume_source.h): picks the format from the spec.
#include "storage/sources/metaimage_source.h"
#include "storage/sources/nrrd_source.h"
#include "storage/sources/raw_source.h"
#include "storage/sources/slice_stack_source.h"
#include "storage/volume_source.h"

namespace voxstore {
namespace {

bool HasExtension(const std::string& path, std::string_view ext) {
  return path.size() >= ext.size() && path.compare(path.size() - ext.size(), ext.size(), ext) == 0;
}

}  // namespace

Result<std::unique_ptr<VolumeSource>> OpenVolumeSource(FileSystem* fs, const SourceSpec& spec) {
  if (!spec.slice_pattern.empty()) return OpenSliceStackSource(fs, spec.path, spec.slice_pattern, spec.raw);
  if (!fs->FileExists(spec.path)) return Status::NotFound(spec.path + ": no such file or directory");
  if (fs->IsDirectory(spec.path)) {
    return Status::InvalidArgument(spec.path +
                                   ": is a directory; a slice stack needs a slice pattern (e.g. CThead.%d)");
  }
  if (HasExtension(spec.path, ".nrrd") || HasExtension(spec.path, ".nhdr"))
    return OpenNrrdSource(fs, spec.path);
  if (HasExtension(spec.path, ".mhd") || HasExtension(spec.path, ".mha"))
    return OpenMetaImageSource(fs, spec.path);
  return OpenRawSource(fs, spec.path, spec.raw);
}

}  // namespace voxstore
