#include "render/paged_volume.h"

#include <gtest/gtest.h>

#include "render/iso_renderer.h"
#include "tests/render/test_volumes.h"

namespace voxstore::render {
namespace {

constexpr size_t kUnlimited = size_t{1} << 40;

class PagedVolumeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    testing::ArrayVolumeSource<uint8_t> source(dims_, testing::WavyField(dims_, 4));
    const int sizes[] = {4, 8};
    ASSERT_TRUE(BuildBlockDirectory(fs_.get(), "vol", &source, sizes).ok());
  }
  std::unique_ptr<PagedVolume> Built(int b) {
    return std::make_unique<PagedVolume>(OpenBlockDirectory(fs_.get(), "vol", b).value(), kUnlimited);
  }

  Dims dims_{37, 30, 26};
  std::unique_ptr<FileSystem> fs_ = NewMemoryFileSystem();
};

TEST_F(PagedVolumeTest, RendersTheSameImageFromStoredAndRebuiltIndexes) {
  for (int b : {4, 8}) {
    auto stored = OpenPagedVolume(fs_.get(), "vol", b, kUnlimited);
    ASSERT_TRUE(stored.ok()) << stored.status().message();
    ASSERT_NE((*stored)->stored_index(), nullptr);
    auto built = Built(b);
    ASSERT_EQ(built->stored_index(), nullptr);
    ASSERT_EQ((*stored)->bono().nodes().size(), built->bono().nodes().size());
    for (uint32_t id = 0; id < built->grid().total(); ++id) {
      EXPECT_EQ((*stored)->cache().Get(id).value()->octree, built->cache().Get(id).value()->octree) << "block " << id;
    }
    const Camera camera = MakeViewCamera(ViewKind::kFar, 45, 22.5, dims_, 48, 40);
    for (int k : {0, 22}) {
      auto a = RenderIsosurface(stored->get(), camera, {120.5, k, 2, true});
      auto e = RenderIsosurface(built.get(), camera, {120.5, k, 2, true});
      ASSERT_TRUE(a.ok() && e.ok());
      EXPECT_EQ(a->image.depth, e->image.depth) << "b " << b << " k " << k;
      EXPECT_EQ(a->image.rgba, e->image.rgba) << "b " << b << " k " << k;
      EXPECT_EQ(a->stats.traversal_steps, e->stats.traversal_steps);
    }
  }
}

TEST_F(PagedVolumeTest, OpensWithoutAnIndexFileAndRejectsACorruptOne) {
  const std::string index_path = JoinPath("vol", index::SpatialIndexFileName(8));
  std::string bytes = ReadFileToString(fs_.get(), index_path).value();
  ASSERT_TRUE(fs_->RemoveFile(index_path).ok());
  auto older = OpenPagedVolume(fs_.get(), "vol", 8, kUnlimited);  // a store written before the index files
  ASSERT_TRUE(older.ok()) << older.status().message();
  EXPECT_EQ((*older)->stored_index(), nullptr);
  bytes.resize(bytes.size() / 2);
  ASSERT_TRUE(WriteFileAtomically(fs_.get(), index_path, bytes).ok());
  auto corrupt = OpenPagedVolume(fs_.get(), "vol", 8, kUnlimited);
  ASSERT_FALSE(corrupt.ok());
  EXPECT_NE(corrupt.status().message().find(index_path), std::string::npos) << corrupt.status().message();
}

}  // namespace
}  // namespace voxstore::render
