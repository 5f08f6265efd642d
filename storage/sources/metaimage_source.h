// MetaImage volumes (ITK/VTK MetaIO): a .mhd header naming a data file (relative to the header's
// directory), or a .mha (or any header) with `ElementDataFile = LOCAL`, the data following the
// header's last line.
//
// Supported fields: `NDims` (3), `DimSize`, `ElementType` (MET_UCHAR, MET_USHORT, MET_SHORT,
// MET_FLOAT), `ElementSpacing`, `BinaryDataByteOrderMSB` / `ElementByteOrderMSB`, `CompressedData`
// (a zlib stream), `HeaderSize` (bytes skipped at the start of the data; -1 = the data are the last
// bytes of an uncompressed file), `ElementNumberOfChannels` (1), `BinaryData` (True) and
// `ElementDataFile` (the last field). Other fields are ignored. A missing or malformed field is a
// one-line error naming the field and header line ("x.mhd:3: field 'DimSize': expected 3
// integers"); an unsupported element type or field value is a one-line Unsupported error naming it.
//
// The returned source owns its data file; it is not thread-safe.
#pragma once

#include <memory>
#include <string>

#include "voxstore/status.h"
#include "voxstore/file_system.h"
#include "voxstore/volume_source.h"

namespace voxstore {

Result<std::unique_ptr<VolumeSource>> OpenMetaImageSource(FileSystem* fs, const std::string& path);

}  // namespace voxstore
