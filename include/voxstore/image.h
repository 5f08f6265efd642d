// Image: a rendered frame — linear RGBA in [0, 1] plus a depth (Z) channel — and its files.
//
// Row 0 is the top row. Z is the Euclidean distance from the camera's eye to the first hit along
// the pixel's ray (DVR: to the first sample with opacity > 0), +inf where nothing was hit
// (DESIGN.md, "Images"). PNG files are 8-bit RGBA (ImageToRgba8's bytes); OpenEXR files hold R, G,
// B, A as half floats and Z as float. Files are written through the FileSystem atomically.
// Thread safety: plain value type; the functions are reentrant.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "voxstore/file_system.h"
#include "voxstore/status.h"

namespace voxstore {

struct Image {
  Image() = default;
  Image(int w, int h)
      : width(w), height(h), rgba(static_cast<size_t>(w) * h * 4, 0.0f),
        depth(static_cast<size_t>(w) * h, std::numeric_limits<float>::infinity()) {}
  size_t Index(int i, int j) const { return static_cast<size_t>(j) * width + i; }

  int width = 0, height = 0;
  std::vector<float> rgba;   // 4 floats per pixel, row-major from the top row
  std::vector<float> depth;  // Z per pixel
};

// The 8-bit RGBA of a PNG: each channel clamped to [0, 1], times 255, rounded to nearest.
std::vector<uint8_t> ImageToRgba8(const Image& image);
// The PNG file's bytes (libpng), for callers that send rather than store them.
Result<std::string> EncodePng(const Image& image);

// OK when `path` ends in .png or .exr, the outputs WriteImage knows.
Status CheckImagePath(const std::string& path);
// Writes PNG for ".png", OpenEXR (half RGBA + float Z) for ".exr"; anything else is an error.
Status WriteImage(FileSystem* fs, const std::string& path, const Image& image);

}  // namespace voxstore
