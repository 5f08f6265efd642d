// PNG encoding through libpng's simplified API, in memory.
#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "voxstore/image.h"

namespace voxstore {

std::vector<uint8_t> ImageToRgba8(const Image& image) {
  std::vector<uint8_t> pixels(image.rgba.size());
  for (size_t i = 0; i < pixels.size(); ++i) {
    pixels[i] = static_cast<uint8_t>(std::lround(std::clamp(image.rgba[i], 0.0f, 1.0f) * 255.0f));
  }
  return pixels;
}

Result<std::string> EncodePng(const Image& image) {
  const std::vector<uint8_t> pixels = ImageToRgba8(image);
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGBA;
  png_alloc_size_t size = 0;
  if (!png_image_write_to_memory(&png, nullptr, &size, 0, pixels.data(), 0, nullptr)) {
    return Status::IOError(std::string("PNG encoding failed: ") + png.message);
  }
  std::string bytes(size, '\0');
  if (!png_image_write_to_memory(&png, bytes.data(), &size, 0, pixels.data(), 0, nullptr)) {
    return Status::IOError(std::string("PNG encoding failed: ") + png.message);
  }
  bytes.resize(size);
  return bytes;
}

}  // namespace voxstore
