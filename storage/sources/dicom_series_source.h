// DICOM series: a directory of single-frame DICOM files, one slice each, read with GDCM; or a
// DICOMDIR file (or a directory holding one), whose IMAGE records name the files (relative to its
// folder, in any subfolders).
//
// Files are grouped by SeriesInstanceUID; a directory holding several series needs `series` (the
// error lists them with their file counts). Slices are ordered by the projection of
// ImagePositionPatient on the slice normal (row × column of ImageOrientationPatient), not by file
// name. Spacing: x = PixelSpacing[1] (between columns), y = PixelSpacing[0] (between rows), z = the
// mean distance between consecutive slice positions. Samples: 8-bit unsigned or 16-bit (signed or
// not, PixelRepresentation), one channel, any transfer syntax GDCM decodes. Rescale Slope/Intercept
// are applied (int16 when they are integers and the BitsStored range fits, else uint16 if that
// fits, float32 otherwise); they must be the same in every slice. Files that are not DICOM are skipped.
//
// Errors are one line naming the directory (or the file) and what was expected: no DICOM files,
// several series, a slice of another size or type, missing or repeated positions, uneven spacing.
// GDCM opens the files by path (outside FileSystem). The returned source reads one file per slice;
// it is not thread-safe.
#pragma once

#include <memory>
#include <string>

#include "voxstore/status.h"
#include "voxstore/volume_source.h"

namespace voxstore {

// `directory`: a folder, or the path of a DICOMDIR.
Result<std::unique_ptr<VolumeSource>> OpenDicomSeriesSource(const std::string& directory,
                                                            const std::string& series);

}  // namespace voxstore
