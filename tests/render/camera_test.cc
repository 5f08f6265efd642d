#include "render/camera.h"

#include <gtest/gtest.h>

#include <cmath>

namespace voxstore::render {
namespace {

TEST(CameraTest, ParsesTheDesignJsonAndRoundTrips) {
  auto c = ParseCameraJson(
      R"({"eye":[10,20,30], "center":[1,2,3], "up":[0,0,1], "fovy_deg":40, "width":320, "height":200})", "cam.json");
  ASSERT_TRUE(c.ok()) << c.status().message();
  EXPECT_EQ(c->eye, (Vec3{10, 20, 30}));
  EXPECT_EQ(c->width, 320);
  auto again = ParseCameraJson(CameraToJson(*c), "again");
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->center, c->center);
  EXPECT_EQ(again->fovy_deg, 40);
}

TEST(CameraTest, RejectsBadJsonWithOneLineNamingTheField) {
  EXPECT_EQ(ParseCameraJson("{", "cam.json").status().message(), "cam.json: not a JSON object");
  EXPECT_EQ(ParseCameraJson(R"({"eye":[1,2], "center":[0,0,0], "up":[0,0,1], "fovy_deg":30, "width":8, "height":8})",
                            "cam.json")
                .status()
                .message(),
            "cam.json: \"eye\" must be an array of 3 numbers");
  EXPECT_EQ(ParseCameraJson(R"({"eye":[0,0,5], "center":[0,0,0], "up":[0,0,1], "fovy_deg":30, "width":8, "height":8})",
                            "cam.json")
                .status()
                .message(),
            "cam.json: up must not be parallel to center - eye");
  EXPECT_FALSE(ParseCameraJson(R"({"eye":[0,5,0], "center":[0,0,0], "up":[0,0,1], "fovy_deg":0, "width":8, "height":8})",
                               "cam.json")
                   .ok());
}

TEST(CameraTest, RaysFollowTheDesignFormulaAndProjectBack) {
  Camera c;
  c.eye = {5, -40, 7};
  c.center = {5, 0, 7};
  c.up = {0, 0, 1};
  c.fovy_deg = 60;
  c.width = 40;
  c.height = 20;
  const CameraRays rays(c);
  // f = +y, r = f x up = +x, u = +z, s = tan 30°.
  const double s = std::tan(M_PI / 6);
  const Vec3 d = rays.Direction(0, 0);
  const Vec3 expected = Normalize(Vec3{(0.5 / 40 * 2 - 1) * s * 2, 1, (1 - 0.5 / 20 * 2) * s});
  EXPECT_NEAR(d.x, expected.x, 1e-12);
  EXPECT_NEAR(d.y, expected.y, 1e-12);
  EXPECT_NEAR(d.z, expected.z, 1e-12);
  for (int j : {0, 7, 19})
    for (int i : {0, 13, 39}) {
      double px, py, depth;
      rays.Project(c.eye + rays.Direction(i, j) * 25.0, &px, &py, &depth);
      EXPECT_NEAR(px, i + 0.5, 1e-9);
      EXPECT_NEAR(py, j + 0.5, 1e-9);
      EXPECT_GT(depth, 0);
    }
}

TEST(CameraTest, FarViewShowsTheWholeVolumeAndCloseViewZoomsSixteenToOne) {
  const Dims d{64, 48, 32};
  const Camera far = MakeViewCamera(ViewKind::kFar, 45, 22.5, d, 100, 80);
  const Camera close = MakeViewCamera(ViewKind::kClose, 45, 22.5, d, 100, 80);
  EXPECT_EQ(far.eye, close.eye);
  const CameraRays far_rays(far), close_rays(close);
  double min_x = 1e9, max_x = -1e9;
  for (int c = 0; c < 8; ++c) {
    const Vec3 p{(c & 1) ? 63.0 : 0.0, (c & 2) ? 47.0 : 0.0, (c & 4) ? 31.0 : 0.0};
    double px, py, depth;
    far_rays.Project(p, &px, &py, &depth);
    EXPECT_GE(px, 0);
    EXPECT_LE(px, 100);
    EXPECT_GE(py, 0);
    EXPECT_LE(py, 80);
    min_x = std::min(min_x, px);
    max_x = std::max(max_x, px);
  }
  // The close view magnifies 4x per axis (16x in area) about the centre.
  double px, py, depth;
  const Vec3 off = far.center + Vec3{3, -2, 4};
  far_rays.Project(off, &px, &py, &depth);
  double cx, cy;
  close_rays.Project(off, &cx, &cy, &depth);
  EXPECT_NEAR(cx - 50, 4 * (px - 50), 1e-6);
  EXPECT_NEAR(cy - 40, 4 * (py - 40), 1e-6);
  EXPECT_EQ(ParseViewKind("near").status().message(), "view 'near': expected far or close");
  // Looking straight down z picks +y as up.
  EXPECT_EQ(MakeViewCamera(ViewKind::kFar, 0, 0, d, 10, 10).up, (Vec3{0, 1, 0}));
}

}  // namespace
}  // namespace voxstore::render
