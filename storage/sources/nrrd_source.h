// NRRD volumes (teem's format, NRRD0001-NRRD0005): an attached header (.nrrd, data after the blank
// line that ends the header) or a detached one (.nhdr, or any header with a `data file:` field,
// resolved relative to the header's directory).
//
// Supported fields: `dimension` (3, or 4 with a leading axis of size 1), `sizes`, `type` (every
// NRRD spelling of uchar, ushort, short and float), `encoding` (raw, gzip), `endian`, `spacings` or
// `space directions` (spacing = vector norm), `byte skip` (in the decompressed bytes for gzip; -1 =
// data at the end of a raw file), `data file`. Comments, key:=value pairs and other fields are
// ignored. A missing or malformed field is a one-line error naming the field and header line
// ("head.nhdr:4: field 'sizes': expected 3 integers"); an unsupported type, encoding or field value
// is a one-line Unsupported error naming it.
//
// The returned source owns its data file; it is not thread-safe.
#pragma once

#include <memory>
#include <string>

#include "voxstore/status.h"
#include "voxstore/file_system.h"
#include "voxstore/volume_source.h"

namespace voxstore {

Result<std::unique_ptr<VolumeSource>> OpenNrrdSource(FileSystem* fs, const std::string& path);

}  // namespace voxstore
