// TIFF stacks (.tif, .tiff, .btf, .tf8): one page (image file directory) per z slice, classic TIFF
// or BigTIFF, read with libtiff through FileSystem (TIFFClientOpen over ReadableFile::ReadAt); or a
// directory of TIFF slices named by a pattern (`--slices img_%04d.tif`), whose pages follow each
// other in the order of the files' numbers (usually one page per file).
//
// Every page must be one grey channel of the same width, height and sample type: 8-bit unsigned
// (uint8), 16-bit unsigned or signed (uint16, int16), 32-bit IEEE float (float32); strips or tiles,
// any compression libtiff decodes, either byte order. At least two pages (a grid needs two slices).
// The page offsets are collected when the file is opened, so a slab read jumps straight to its
// pages and decodes only them (one page at a time: the memory beyond the caller's slab is one tile
// or strip; a directory keeps one file open at a time). Spacing stays 1. Errors are one line naming the file and, where it applies, the page
// ("stack.tif: page 3: 512x400, expected 512x512 like page 0").
//
// The returned source owns the file; it is not thread-safe.
#pragma once

#include <memory>
#include <string>

#include "voxstore/status.h"
#include "voxstore/file_system.h"
#include "voxstore/volume_source.h"

namespace voxstore {

Result<std::unique_ptr<VolumeSource>> OpenTiffSource(FileSystem* fs, const std::string& path);

// The files of `dir` that `pattern` names (slice_stack_source.h's FindSliceFiles), as one stack.
Result<std::unique_ptr<VolumeSource>> OpenTiffSliceSource(FileSystem* fs, const std::string& dir,
                                                          const std::string& pattern);

}  // namespace voxstore
