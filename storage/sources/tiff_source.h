// TIFF stacks (.tif, .tiff, .btf, .tf8): one page (image file directory) per z slice, classic TIFF
// or BigTIFF, read with libtiff through FileSystem (TIFFClientOpen over ReadableFile::ReadAt).
//
// Every page must be one grey channel of the same width, height and sample type: 8-bit unsigned
// (uint8), 16-bit unsigned or signed (uint16, int16), 32-bit IEEE float (float32); strips or tiles,
// any compression libtiff decodes, either byte order. At least two pages (a grid needs two slices).
// The page offsets are collected when the file is opened, so a slab read jumps straight to its
// pages and decodes only them (one page at a time: the memory beyond the caller's slab is one tile
// or strip). Spacing stays 1. Errors are one line naming the file and, where it applies, the page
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

}  // namespace voxstore
