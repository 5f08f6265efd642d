// Slice stacks: a directory of headerless 2-D slices, one file per z, named by a printf-style
// pattern with one integer conversion (`CThead.%d`, `%03d.raw`, `slice_%4u.img`). Every entry of the
// directory whose name the pattern produces for some number n is a slice; slices are ordered by n
// (gaps are fine) and z = number of slices. Each slice holds dims.x × dims.y samples of RawLayout's
// type and byte order after RawLayout::header_bytes, and must be exactly that long.
//
// Errors are one line: a malformed pattern, no matching file, a slice of the wrong size (named), a
// missing dims or type, dims.z given but unequal to the slice count.
//
// The returned source borrows `fs` (which must outlive it) and opens one slice file at a time. Not
// thread-safe.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "voxstore/status.h"
#include "voxstore/file_system.h"
#include "voxstore/volume_source.h"

namespace voxstore {

// The files of `dir` whose names `pattern` produces, ordered by their number: the slices of a stack
// (raw here, or TIFF files: tiff_source.h). One-line errors for a malformed pattern (or one naming
// another directory) and for no matching file.
Result<std::vector<std::string>> FindSliceFiles(FileSystem* fs, const std::string& dir, const std::string& pattern);

// `layout.dims` gives x and y; its z, when not 0, must equal the number of slices found.
Result<std::unique_ptr<VolumeSource>> OpenSliceStackSource(FileSystem* fs, const std::string& dir,
                                                           const std::string& pattern,
                                                           const RawLayout& layout);

}  // namespace voxstore
