// The image formats the server sends: PNG (voxstore::EncodePng), JPEG (libjpeg-turbo, where the
// build found it) for interactive frames, and OpenEXR (RGBA + Z) for "save image".
// Thread safety: reentrant.
#pragma once

#include <string>
#include <string_view>

#include "voxstore/image.h"
#include "voxstore/status.h"

namespace voxstore::tools::serve {

struct EncodedImage {
  std::string bytes;
  std::string content_type;  // image/png, image/jpeg, image/x-exr
};

// Whether this build can write JPEG.
bool HaveJpeg();

// `format`: "png", "jpeg", "exr", or "auto": JPEG for frames of more than kAutoJpegPixels pixels
// (where PNG's size, not the encoder, dominates the frame's time on the wire) when available, else
// PNG. `quality` 1..100 (JPEG only). JPEG has no alpha: the frame is put over black.
Result<EncodedImage> EncodeImage(const Image& image, std::string_view format, int quality);

inline constexpr int kAutoJpegPixels = 128 * 128;

}  // namespace voxstore::tools::serve
