// Image: a rendered frame, linear RGBA in [0, 1] plus a depth (Z) channel, and its writers.
//
// Row 0 is the top row. Z is the Euclidean distance from the camera's eye to the first hit along
// the pixel's ray, +inf where nothing was hit (DESIGN.md, "Images"). PNG output is 8-bit RGBA
// (libpng); OpenEXR output has R, G, B, A as half or float and Z as float. Files are written
// through the FileSystem atomically. Thread safety: plain value type; the writers are reentrant.
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "voxstore/status.h"
#include "voxstore/file_system.h"

namespace voxstore::render {

struct Image {
  Image() = default;
  Image(int w, int h)
      : width(w), height(h), rgba(static_cast<size_t>(w) * h * 4, 0.0f),
        depth(static_cast<size_t>(w) * h, std::numeric_limits<float>::infinity()) {}
  size_t Index(int i, int j) const { return static_cast<size_t>(j) * width + i; }

  int width = 0, height = 0;
  std::vector<float> rgba;   // 4 floats per pixel
  std::vector<float> depth;  // Z per pixel
};

enum class ExrPixelType { kHalf, kFloat };

Status WritePng(FileSystem* fs, const std::string& path, const Image& image);
Status WriteExr(FileSystem* fs, const std::string& path, const Image& image, ExrPixelType type);
// Reads an OpenEXR file with R, G, B, A and Z channels (as WriteExr writes them).
Result<Image> ReadExr(FileSystem* fs, const std::string& path);
// OK when `path` ends in .png or .exr, the outputs WriteImage knows.
Status CheckImagePath(const std::string& path);
// Writes PNG for ".png", OpenEXR (half RGBA) for ".exr"; anything else is an error.
Status WriteImage(FileSystem* fs, const std::string& path, const Image& image);

}  // namespace voxstore::render
