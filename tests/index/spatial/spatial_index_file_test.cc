#include "index/spatial/spatial_index_file.h"

#include <gtest/gtest.h>

#include <vector>

#include "storage/base/checksum.h"
#include "storage/base/endian.h"
#include "storage/blocks/block_file_writer.h"
#include "tests/render/test_volumes.h"

namespace voxstore::index {
namespace {

// A block file of `values` (block size b) and its spatial index file on an in-memory file system.
class SpatialIndexFileTest : public ::testing::Test {
 protected:
  template <typename T>
  void Write(Dims dims, const std::vector<T>& values, int b) {
    testing::ArrayVolumeSource<T> source(dims, values);
    ASSERT_TRUE(BlockFileWriter::Write(fs_.get(), "blocks.vxb", &source, b).ok());
    blocks_ = BlockFileReader::Open(fs_.get(), "blocks.vxb").value();
    auto summary = WriteSpatialIndexFile(fs_.get(), "spatial.vxs", *blocks_);
    ASSERT_TRUE(summary.ok()) << summary.status().message();
    summary_ = *summary;
  }
  Result<std::unique_ptr<SpatialIndexFile>> Open() {
    return SpatialIndexFile::Open(fs_.get(), "spatial.vxs", blocks_->grid(), blocks_->type());
  }
  // Stored == rebuilt: the BONO tree node for node, every block's octree node for node.
  void ExpectStoredEqualsRebuilt() {
    auto stored = Open();
    ASSERT_TRUE(stored.ok()) << stored.status().message();
    const BlockGrid& grid = blocks_->grid();
    std::vector<ValueRange> ranges(static_cast<size_t>(grid.total()));
    for (uint32_t id = 0; id < ranges.size(); ++id) {
      ranges[id] = {static_cast<float>(blocks_->entry(id).vmin), static_cast<float>(blocks_->entry(id).vmax)};
    }
    const BonoTree rebuilt = BonoTree::Build(grid.counts(), ranges);
    const BonoTree& bono = (*stored)->bono();
    ASSERT_EQ(bono.nodes().size(), rebuilt.nodes().size());
    EXPECT_EQ(bono.root_level(), rebuilt.root_level());
    for (size_t i = 0; i < rebuilt.nodes().size(); ++i) {
      const BonoTree::Node &a = bono.nodes()[i], &e = rebuilt.nodes()[i];
      EXPECT_TRUE(a.range == e.range && a.first == e.first && a.child_mask == e.child_mask && a.level == e.level)
          << "BONO node " << i;
    }
    std::vector<float> values(grid.ValueCount());
    uint64_t stored_blocks = 0;
    for (uint32_t id = 0; id < ranges.size(); ++id) {
      ASSERT_TRUE(blocks_->ReadBlockAsFloat(id, values.data()).ok());
      auto octree = (*stored)->ReadOctree(id);
      ASSERT_TRUE(octree.ok()) << octree.status().message();
      // Constant blocks are not stored: the caller builds theirs.
      EXPECT_EQ(octree->has_value(), !blocks_->entry(id).constant()) << "block " << id;
      if (*octree) {
        EXPECT_EQ(**octree, BlockOctree::Build(values.data(), grid.b(), grid.CellExtent(id))) << "block " << id;
        ++stored_blocks;
      }
    }
    EXPECT_GT(stored_blocks, 0u);
    EXPECT_EQ((*stored)->summary().bono_bytes, rebuilt.SerializedBytes(blocks_->type()));
    EXPECT_EQ((*stored)->summary().octree_bytes, stored_blocks * BlockOctree::SerializedBytes(grid.b(), blocks_->type()));
    EXPECT_EQ((*stored)->summary().file_bytes, fs_->GetFileSize("spatial.vxs").value());
  }
  // Replaces the index file by `mutate` applied to its bytes.
  template <typename Fn>
  void Mutate(Fn&& mutate) {
    std::string bytes = ReadFileToString(fs_.get(), "spatial.vxs").value();
    mutate(bytes);
    ASSERT_TRUE(WriteFileAtomically(fs_.get(), "spatial.vxs", bytes).ok());
  }
  static void ExpectOneLineNamingTheFile(const Status& s) {
    EXPECT_FALSE(s.ok());
    EXPECT_NE(s.message().find("spatial.vxs"), std::string::npos) << s.message();
    EXPECT_EQ(s.message().find('\n'), std::string::npos) << s.message();
  }

  std::unique_ptr<FileSystem> fs_ = NewMemoryFileSystem();
  std::unique_ptr<BlockFileReader> blocks_;
  SpatialIndexSummary summary_;
  uint32_t first_stored_ = 0;
};

TEST_F(SpatialIndexFileTest, StoredIndexesEqualRebuiltOnesForEveryTypeAndBlockSize) {
  const Dims dims{21, 17, 13};  // partial blocks at every +face, constant blocks in z < 5
  for (int b : {4, 8}) {
    Write(dims, testing::WavyField(dims, 5), b);
    ExpectStoredEqualsRebuilt();
    Write(dims, testing::SampleField<uint16_t>(dims, [](double x, double y, double z) { return 40 * x + 7 * y * z; }),
          b);
    ExpectStoredEqualsRebuilt();
    Write(dims, testing::SampleField<int16_t>(dims, [](double x, double y, double z) { return 9 * x - 31 * y + z; }),
          b);
    ExpectStoredEqualsRebuilt();
    Write(dims, testing::SphereDistance(dims, 10.3, 8.1, 6.7), b);
    ExpectStoredEqualsRebuilt();
  }
}

TEST_F(SpatialIndexFileTest, CorruptOrTruncatedFilesAreOneLineErrorsNamingTheFile) {
  const Dims dims{40, 33, 29};
  Write(dims, testing::WavyField(dims, 9), 4);  // blocks in z < 8 are constant: not stored
  while (blocks_->entry(first_stored_).constant()) ++first_stored_;
  ASSERT_GT(first_stored_, 0u);
  const std::string good = ReadFileToString(fs_.get(), "spatial.vxs").value();
  const size_t records = 64 + summary_.bono_bytes;
  struct Case {
    const char* what;
    size_t flip;  // byte to flip; npos: truncate instead
  };
  for (const Case& c : {Case{"header", 20}, Case{"bono", 64 + 100}, Case{"table", good.size() - 40},
                        Case{"footer", good.size() - 3}, Case{"truncated", std::string::npos}}) {
    Mutate([&](std::string& bytes) {
      bytes = good;
      if (c.flip == std::string::npos) {
        bytes.resize(bytes.size() - 100);
      } else {
        bytes[c.flip] ^= 0x20;
      }
    });
    ExpectOneLineNamingTheFile(Open().status());
  }
  // Header fields that the size check must not divide by or add up unchecked (found by the spatial
  // index fuzzer: 0 records per chunk), under a valid header checksum.
  for (const auto& [offset, value] : {std::pair<size_t, uint64_t>{40, 0}, {32, ~uint64_t{0} - 100}}) {
    Mutate([&](std::string& bytes) {
      bytes = good;
      StoreLE<uint64_t>(bytes.data() + offset, value);
      StoreLE<uint64_t>(bytes.data() + 56, Checksum64(bytes.data(), 56));
    });
    const Status s = Open().status();
    ExpectOneLineNamingTheFile(s);
    EXPECT_NE(s.message().find("which its header does not describe"), std::string::npos) << s.message();
  }
  // A flipped octree record opens (the chunk table is intact) and fails the read of its chunk only.
  Mutate([&](std::string& bytes) {
    bytes = good;
    bytes[records + 5] ^= 0x01;
  });
  auto opened = Open();
  ASSERT_TRUE(opened.ok()) << opened.status().message();
  ExpectOneLineNamingTheFile((*opened)->ReadOctree(first_stored_).status());
  EXPECT_TRUE((*opened)->ReadOctree(static_cast<uint32_t>(blocks_->grid().total() - 1)).ok());
  // An index file of another block file.
  Mutate([&](std::string& bytes) { bytes = good; });
  auto other = SpatialIndexFile::Open(fs_.get(), "spatial.vxs", BlockGrid(dims, 8), blocks_->type());
  ExpectOneLineNamingTheFile(other.status());
  auto empty = fs_->NewWritableFile("empty.vxs").value();
  ASSERT_TRUE(empty->Close().ok());
  auto none = SpatialIndexFile::Open(fs_.get(), "empty.vxs", blocks_->grid(), blocks_->type());
  EXPECT_FALSE(none.ok());
  EXPECT_NE(none.status().message().find("empty.vxs"), std::string::npos);
}

}  // namespace
}  // namespace voxstore::index
