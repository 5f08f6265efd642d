#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "render/image.h"

namespace voxstore::render {
namespace {

Image Gradient(int w, int h) {
  Image image(w, h);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const size_t p = image.Index(i, j);
      image.rgba[4 * p + 0] = i / float(w);
      image.rgba[4 * p + 1] = j / float(h);
      image.rgba[4 * p + 2] = 0.25f;
      image.rgba[4 * p + 3] = (i + j) % 2 ? 1.0f : 0.0f;
      if ((i + j) % 3) image.depth[p] = 10.0f + i * 0.125f + j;
    }
  return image;
}

TEST(ImageIoTest, FloatExrRoundTripsColourAndDepthIncludingInfinity) {
  auto fs = NewMemoryFileSystem();
  const Image image = Gradient(13, 7);
  ASSERT_TRUE(WriteExr(fs.get(), "a.exr", image, ExrPixelType::kFloat).ok());
  auto back = ReadExr(fs.get(), "a.exr");
  ASSERT_TRUE(back.ok()) << back.status().message();
  ASSERT_EQ(back->width, 13);
  ASSERT_EQ(back->height, 7);
  EXPECT_EQ(back->rgba, image.rgba);
  for (size_t p = 0; p < image.depth.size(); ++p) EXPECT_EQ(back->depth[p], image.depth[p]) << p;
  EXPECT_TRUE(std::isinf(back->depth[0]));
}

TEST(ImageIoTest, HalfExrKeepsDepthAsFloat) {
  auto fs = NewMemoryFileSystem();
  const Image image = Gradient(9, 5);
  ASSERT_TRUE(WriteImage(fs.get(), "b.exr", image).ok());
  auto back = ReadExr(fs.get(), "b.exr").value();
  for (size_t i = 0; i < image.rgba.size(); ++i) EXPECT_NEAR(back.rgba[i], image.rgba[i], 1e-3);
  for (size_t p = 0; p < image.depth.size(); ++p) EXPECT_EQ(back.depth[p], image.depth[p]);
}

TEST(ImageIoTest, WritesPngAndRejectsOtherExtensions) {
  auto fs = NewMemoryFileSystem();
  ASSERT_TRUE(WriteImage(fs.get(), "c.png", Gradient(16, 16)).ok());
  const std::string bytes = ReadFileToString(fs.get(), "c.png").value();
  ASSERT_GT(bytes.size(), 24u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
  EXPECT_EQ(bytes[16 + 3], 16);  // IHDR width, big-endian
  EXPECT_EQ(WriteImage(fs.get(), "c.tiff", Gradient(2, 2)).message(), "c.tiff: output must end in .png or .exr");
  EXPECT_FALSE(ReadExr(fs.get(), "c.png").ok());
}

}  // namespace
}  // namespace voxstore::render
