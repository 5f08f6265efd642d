#include "render/iso_renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "render/block_source.h"
#include "tests/render/test_volumes.h"

namespace voxstore::render {
namespace {

constexpr size_t kUnlimited = size_t{1} << 40;

// A volume held as floats, its block directory (b = 4 and 8) on an in-memory file system.
class Scene {
 public:
  template <typename T>
  Scene(Dims dims, const std::vector<T>& values) : dims_(dims), values_(values.begin(), values.end()) {
    testing::ArrayVolumeSource<T> source(dims, values);
    const int sizes[] = {4, 8};
    EXPECT_TRUE(BuildBlockDirectory(fs_.get(), "vol", &source, sizes).ok());
  }
  std::unique_ptr<PagedVolume> Open(int b, size_t budget = kUnlimited) {
    return std::make_unique<PagedVolume>(OpenBlockDirectory(fs_.get(), "vol", b).value(), budget);
  }
  IsoRenderResult Render(int b, const Camera& camera, double iso, int k, int threads, size_t budget = kUnlimited) {
    auto volume = Open(b, budget);
    auto result = RenderIsosurface(volume.get(), camera, {iso, k, threads, true});
    EXPECT_TRUE(result.ok()) << result.status().message();
    return std::move(result).value();
  }
  // Trilinear reconstruction straight from the volume array.
  double Sample(const Vec3& p) const {
    const int64_t n[3] = {dims_.x, dims_.y, dims_.z};
    int64_t c[3];
    double w[3];
    for (int a = 0; a < 3; ++a) {
      c[a] = std::clamp<int64_t>(static_cast<int64_t>(std::floor(p[a])), 0, n[a] - 2);
      w[a] = p[a] - c[a];
    }
    double f = 0;
    for (int k = 0; k < 8; ++k) {
      const int64_t x = c[0] + (k & 1), y = c[1] + ((k >> 1) & 1), z = c[2] + (k >> 2);
      f += values_[x + dims_.x * (y + dims_.y * z)] * ((k & 1) ? w[0] : 1 - w[0]) * ((k & 2) ? w[1] : 1 - w[1]) *
           ((k & 4) ? w[2] : 1 - w[2]);
    }
    return f;
  }
  // Oracle: march the ray through the volume box in steps of 0.02 voxel, bisect the first change.
  std::optional<double> March(const Vec3& eye, const Vec3& d, double iso) const {
    double t0 = 0, t1 = 1e30;
    const double hi[3] = {double(dims_.x - 1), double(dims_.y - 1), double(dims_.z - 1)};
    for (int a = 0; a < 3; ++a) {
      if (d[a] == 0) continue;
      double ta = (0 - eye[a]) / d[a], tb = (hi[a] - eye[a]) / d[a];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
    if (t0 > t1) return std::nullopt;
    auto inside = [&](double t) { return Sample(eye + d * t) >= iso; };
    const bool start = inside(t0);
    for (double prev = t0, t = t0 + 0.02; prev < t1; prev = t, t += 0.02) {
      const double tt = std::min(t, t1);
      if (inside(tt) != start) {
        double lo = prev, hi_t = tt;
        for (int it = 0; it < 60; ++it) {
          const double mid = 0.5 * (lo + hi_t);
          (inside(mid) == start ? lo : hi_t) = mid;
        }
        return 0.5 * (lo + hi_t);
      }
    }
    return std::nullopt;
  }
  FileSystem* fs() { return fs_.get(); }
  const Dims& dims() const { return dims_; }

 private:
  std::unique_ptr<FileSystem> fs_ = NewMemoryFileSystem();
  Dims dims_;
  std::vector<double> values_;
};

bool Hit(const Image& image, size_t p) { return std::isfinite(image.depth[p]); }

// Pixels next to a change of hit status or a depth jump of over one voxel.
bool Silhouette(const Image& image, int i, int j) {
  const size_t p = image.Index(i, j);
  for (int dj = -1; dj <= 1; ++dj)
    for (int di = -1; di <= 1; ++di) {
      const int x = i + di, y = j + dj;
      if (x < 0 || y < 0 || x >= image.width || y >= image.height) continue;
      const size_t q = image.Index(x, y);
      if (Hit(image, p) != Hit(image, q)) return true;
      if (Hit(image, p) && std::abs(image.depth[p] - image.depth[q]) > 1.0f) return true;
    }
  return false;
}

void ExpectSameImage(const Image& a, const Image& b, const std::string& what) {
  ASSERT_EQ(a.rgba.size(), b.rgba.size());
  int64_t differ = 0;
  for (size_t p = 0; p < a.depth.size(); ++p) {
    const bool same = (a.depth[p] == b.depth[p]) && a.rgba[4 * p] == b.rgba[4 * p] &&
                      a.rgba[4 * p + 1] == b.rgba[4 * p + 1] && a.rgba[4 * p + 3] == b.rgba[4 * p + 3];
    differ += same ? 0 : 1;
  }
  EXPECT_EQ(differ, 0) << what;
}

class WavySceneTest : public ::testing::Test {
 protected:
  static constexpr double kIso = 131.5;
  Dims dims_{48, 44, 40};
  Scene scene_{dims_, testing::WavyField(dims_, 6)};
};

TEST_F(WavySceneTest, ImageAndDepthAreIdenticalForEveryKThreadCountAndBlockSize) {
  const Camera cameras[] = {MakeViewCamera(ViewKind::kFar, 45, 22.5, dims_, 64, 64),
                            MakeViewCamera(ViewKind::kClose, 75, 45, dims_, 72, 56)};
  for (const Camera& camera : cameras) {
    const IsoRenderResult reference = scene_.Render(8, camera, kIso, 0, 1);
    int64_t hits = 0;
    for (float z : reference.image.depth) hits += std::isfinite(z);
    ASSERT_GT(hits, 500);
    for (int b : {4, 8})
      for (int k : {0, 1, 4, 22, 1000})
        for (int threads : {1, 2, 4}) {
          const IsoRenderResult r = scene_.Render(b, camera, kIso, k, threads);
          ExpectSameImage(reference.image, r.image,
                          "b " + std::to_string(b) + " k " + std::to_string(k) + " threads " + std::to_string(threads));
          EXPECT_EQ(r.stats.per_thread.size(), static_cast<size_t>(threads));
          EXPECT_EQ(r.stats.rays - r.stats.rays_without_hit, hits);
          if (k > 0) {
            EXPECT_LE(r.stats.rays, reference.stats.rays);
          }
        }
  }
}

TEST_F(WavySceneTest, SmallListsFillAndResumeWhileLargeListsNeverDo) {
  const Camera camera = MakeViewCamera(ViewKind::kFar, 15, 45, dims_, 64, 64);
  const IsoRenderResult small = scene_.Render(4, camera, kIso, 1, 2);
  EXPECT_GT(small.stats.lists_full, 0);
  EXPECT_GT(small.stats.resumed_rays, 0);
  const IsoRenderResult large = scene_.Render(4, camera, kIso, 1000, 2);
  EXPECT_EQ(large.stats.lists_full, 0);
  EXPECT_EQ(large.stats.resumed_rays, 0);
  const IsoRenderResult octree = scene_.Render(4, camera, kIso, 0, 2);
  EXPECT_EQ(octree.stats.rays, 64 * 64);
  EXPECT_LT(large.stats.traversal_steps, octree.stats.traversal_steps);
}

TEST_F(WavySceneTest, DepthMatchesADenseSamplingRayMarcher) {
  for (const Camera& camera : {MakeViewCamera(ViewKind::kFar, 45, 45, dims_, 64, 64),
                               MakeViewCamera(ViewKind::kClose, 15, 22.5, dims_, 64, 64)}) {
    const Image image = scene_.Render(8, camera, kIso, 22, 2).image;
    const CameraRays rays(camera);
    int64_t compared = 0, mask_mismatch = 0;
    for (int j = 0; j < image.height; ++j)
      for (int i = 0; i < image.width; ++i) {
        const size_t p = image.Index(i, j);
        const std::optional<double> oracle = scene_.March(camera.eye, rays.Direction(i, j), kIso);
        const bool silhouette = Silhouette(image, i, j);
        if (oracle.has_value() != Hit(image, p)) {
          ++mask_mismatch;
          EXPECT_TRUE(silhouette) << "pixel " << i << "," << j;
          continue;
        }
        if (!oracle || silhouette) continue;
        ++compared;
        EXPECT_NEAR(image.depth[p], *oracle, 0.01) << "pixel " << i << "," << j;
      }
    EXPECT_GT(compared, 300);
    EXPECT_LT(mask_mismatch, 20);
  }
}

TEST_F(WavySceneTest, RendersTheSameImageWithACacheSmallerThanTheData) {
  const Camera camera = MakeViewCamera(ViewKind::kFar, 75, 22.5, dims_, 64, 64);
  const IsoRenderResult full = scene_.Render(4, camera, kIso, 22, 2);
  auto volume = scene_.Open(4, 0);
  const size_t budget = 16 * volume->cache().BlockBytes();
  ASSERT_LT(budget, volume->grid().total() * volume->cache().BlockBytes() / 20);
  auto small_volume = scene_.Open(4, budget);
  auto small = RenderIsosurface(small_volume.get(), camera, {kIso, 22, 2, true});
  ASSERT_TRUE(small.ok());
  ExpectSameImage(full.image, small->image, "small cache");
  EXPECT_GT(small_volume->cache().stats().evictions, 0);
  EXPECT_LE(small_volume->cache().resident_bytes(), budget);
}

TEST_F(WavySceneTest, EyeInsideTheVolumeRendersTheSameWithListsAndWithout) {
  Camera camera;
  camera.eye = {20.3, 18.7, 25.1};
  camera.center = {30, 30, 10};
  camera.up = {0, 0, 1};
  camera.fovy_deg = 70;
  camera.width = camera.height = 48;
  const IsoRenderResult octree = scene_.Render(8, camera, kIso, 0, 2);
  const IsoRenderResult hybrid = scene_.Render(4, camera, kIso, 4, 2);
  ExpectSameImage(octree.image, hybrid.image, "eye inside");
}

TEST_F(WavySceneTest, ReportsACorruptBlockFileInOneLine) {
  const Camera camera = MakeViewCamera(ViewKind::kFar, 45, 22.5, dims_, 32, 32);
  // Damage every payload byte range start: whichever active block the renderer needs first is bad.
  std::string data = ReadFileToString(scene_.fs(), "vol/blocks8.vxb").value();
  auto reader = BlockFileReader::Open(scene_.fs(), "vol/blocks8.vxb").value();
  for (uint32_t id = 0; id < reader->grid().total(); ++id) {
    if (!reader->entry(id).constant()) data[reader->entry(id).payload_offset + 100] ^= 0x21;
  }
  ASSERT_TRUE(WriteFileAtomically(scene_.fs(), "vol/blocks8.vxb", data).ok());
  auto volume = scene_.Open(8);
  for (int k : {0, 22}) {
    auto result = RenderIsosurface(volume.get(), camera, {kIso, k, 2, true});
    ASSERT_FALSE(result.ok());
    EXPECT_EQ(result.status().code(), Status::Code::kCorruption);
    EXPECT_NE(result.status().message().find("vol/blocks8.vxb: block "), std::string::npos);
    EXPECT_NE(result.status().message().find(" checksum mismatch"), std::string::npos);
    EXPECT_EQ(result.status().message().find('\n'), std::string::npos);
  }
}

TEST(SphereSceneTest, DepthMatchesTheAnalyticSphere) {
  const Dims dims{56, 56, 56};
  const Vec3 c{27.3, 28.1, 26.6};
  const double radius = 17;
  Scene scene(dims, testing::SphereDistance(dims, c.x, c.y, c.z));
  for (const Camera& camera : {MakeViewCamera(ViewKind::kFar, 45, 22.5, dims, 96, 96),
                               MakeViewCamera(ViewKind::kFar, 75, 45, dims, 80, 64)}) {
    const Image image = scene.Render(4, camera, radius, 22, 2).image;
    const CameraRays rays(camera);
    int64_t compared = 0;
    for (int j = 0; j < image.height; ++j)
      for (int i = 0; i < image.width; ++i) {
        const Vec3 d = rays.Direction(i, j);
        const Vec3 m = camera.eye - c;
        const double b = Dot(m, d), disc = b * b - (Dot(m, m) - radius * radius);
        const double miss_distance = std::sqrt(std::max(0.0, Dot(m, m) - b * b));  // ray to centre
        const size_t p = image.Index(i, j);
        if (std::abs(miss_distance - radius) < 1.5) continue;  // silhouette
        ASSERT_EQ(disc > 0, Hit(image, p)) << "pixel " << i << "," << j;
        if (disc <= 0) continue;
        ++compared;
        EXPECT_NEAR(image.depth[p], -b - std::sqrt(disc), 0.05) << "pixel " << i << "," << j;
      }
    EXPECT_GT(compared, 250);
  }
}

TEST(ChooseBlockSizeTest, UsesFourWhereAnEightBlockCoversMoreThanTwelvePixels) {
  const Dims dims{256, 256, 256};
  EXPECT_EQ(ChooseBlockSize(MakeViewCamera(ViewKind::kFar, 45, 22.5, dims, 512, 512), dims), 8);
  EXPECT_EQ(ChooseBlockSize(MakeViewCamera(ViewKind::kClose, 45, 22.5, dims, 512, 512), dims), 4);
}

}  // namespace
}  // namespace voxstore::render
