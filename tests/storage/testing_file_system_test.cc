#include "storage/testing_file_system.h"

#include <gtest/gtest.h>

#include "tests/support/test_support.h"

namespace voxstore {
namespace {

void WriteFile(FileSystem* fs, const std::string& path, const std::string& data, bool sync) {
  auto file = fs->NewWritableFile(path);
  ASSERT_TRUE(file.ok()) << file.status().message();
  ASSERT_TRUE((*file)->Append(data.data(), data.size()).ok());
  if (sync) {
    ASSERT_TRUE((*file)->Sync().ok());
  }
  ASSERT_TRUE((*file)->Close().ok());
}

std::string Contents(FileSystem* fs, const std::string& path) {
  auto text = ReadFileToString(fs, path);
  EXPECT_TRUE(text.ok()) << text.status().message();
  return text.ok() ? *text : std::string();
}

TEST(FaultInjectingFileSystemTest, FailsExactlyTheNthAppend) {
  auto base = NewMemoryFileSystem();
  ASSERT_TRUE(base->CreateDirs("/d").ok());
  FaultInjectingFileSystem fs(base.get());
  fs.FailNthWrite(3);
  auto file = fs.NewWritableFile("/d/f");
  ASSERT_TRUE(file.ok());
  EXPECT_TRUE((*file)->Append("a", 1).ok());
  EXPECT_TRUE((*file)->Append("b", 1).ok());
  Status third = (*file)->Append("c", 1);
  ASSERT_FALSE(third.ok());
  EXPECT_EQ(third.code(), Status::Code::kIOError);
  EXPECT_NE(third.message().find("/d/f"), std::string::npos);
  EXPECT_TRUE((*file)->Append("d", 1).ok());  // a one-shot fault
  ASSERT_TRUE((*file)->Close().ok());
  EXPECT_EQ(Contents(base.get(), "/d/f"), "abd");
  EXPECT_EQ(fs.appends(), 4u);
}

TEST(FaultInjectingFileSystemTest, CountsOnlyFilesMatchingTheSubstring) {
  auto base = NewMemoryFileSystem();
  ASSERT_TRUE(base->CreateDirs("/d").ok());
  FaultInjectingFileSystem fs(base.get());
  fs.FailNthWrite(2, "bricks");
  auto other = fs.NewWritableFile("/d/catalog.json");
  auto bricks = fs.NewWritableFile("/d/bricks");
  ASSERT_TRUE(other.ok() && bricks.ok());
  for (int i = 0; i < 5; ++i) EXPECT_TRUE((*other)->Append("x", 1).ok());
  EXPECT_TRUE((*bricks)->Append("x", 1).ok());
  EXPECT_FALSE((*bricks)->Append("x", 1).ok());
  EXPECT_TRUE((*other)->Append("x", 1).ok());
}

TEST(FaultInjectingFileSystemTest, FailedRenameChangesNothing) {
  auto base = NewMemoryFileSystem();
  ASSERT_TRUE(base->CreateDirs("/d").ok());
  FaultInjectingFileSystem fs(base.get());
  WriteFile(&fs, "/d/a", "new", true);
  WriteFile(&fs, "/d/b", "old", true);
  fs.FailRenames(true);
  EXPECT_FALSE(fs.RenameFile("/d/a", "/d/b").ok());
  EXPECT_EQ(Contents(&fs, "/d/a"), "new");
  EXPECT_EQ(Contents(&fs, "/d/b"), "old");
  fs.FailRenames(false);
  EXPECT_TRUE(fs.RenameFile("/d/a", "/d/b").ok());
  EXPECT_EQ(Contents(&fs, "/d/b"), "new");
}

TEST(FaultInjectingFileSystemTest, ShortReadsAndBitFlipsAffectOnlyWhatIsRead) {
  auto base = NewMemoryFileSystem();
  ASSERT_TRUE(base->CreateDirs("/d").ok());
  WriteFile(base.get(), "/d/f", std::string(100, '\0'), true);
  FaultInjectingFileSystem fs(base.get());
  fs.FlipBit("/d/f", 10, 3);
  auto file = fs.NewReadableFile("/d/f");
  ASSERT_TRUE(file.ok());
  std::string buf(100, 'z');
  auto n = (*file)->ReadAt(0, buf.data(), buf.size());
  ASSERT_TRUE(n.ok());
  EXPECT_EQ(*n, 100u);
  EXPECT_EQ(buf[10], char(1 << 3));
  EXPECT_EQ(buf[9], '\0');
  n = (*file)->ReadAt(20, buf.data(), 10);  // does not cover byte 10
  ASSERT_TRUE(n.ok());
  EXPECT_EQ(buf.substr(0, 10), std::string(10, '\0'));
  EXPECT_EQ(Contents(base.get(), "/d/f"), std::string(100, '\0'));  // the file is unchanged

  fs.ShortReads("/d/", 7);
  n = (*file)->ReadAt(0, buf.data(), 50);
  ASSERT_TRUE(n.ok());
  EXPECT_EQ(*n, 7u);
  fs.ClearFaults();
  n = (*file)->ReadAt(0, buf.data(), 50);
  ASSERT_TRUE(n.ok());
  EXPECT_EQ(*n, 50u);
  EXPECT_EQ(buf[10], '\0');
}

TEST(FaultInjectingFileSystemTest, ShortReadsCoveringAByteHitOnlyReadsOverThatByte) {
  auto base = NewMemoryFileSystem();
  ASSERT_TRUE(base->CreateDirs("/d").ok());
  WriteFile(base.get(), "/d/f", std::string(100, 'a'), true);
  FaultInjectingFileSystem fs(base.get());
  fs.ShortReadsCovering("/d/f", 40);
  auto file = fs.NewReadableFile("/d/f");
  ASSERT_TRUE(file.ok());
  std::string buf(100, 'z');
  EXPECT_EQ((*file)->ReadAt(30, buf.data(), 20).value(), 10u);  // covers byte 40
  EXPECT_EQ((*file)->ReadAt(0, buf.data(), 40).value(), 40u);   // ends before it
  EXPECT_EQ((*file)->ReadAt(41, buf.data(), 20).value(), 20u);  // starts after it
  fs.ClearFaults();
  EXPECT_EQ((*file)->ReadAt(30, buf.data(), 20).value(), 20u);
}

void ExpectDropUnsyncedKeepsSyncedBytes(FileSystem* base, const std::string& root) {
  ASSERT_TRUE(base->CreateDirs(root).ok());
  WriteFile(base, JoinPath(root, "before"), "untouched", false);  // not written through the wrapper
  FaultInjectingFileSystem fs(base);
  {
    auto file = fs.NewWritableFile(JoinPath(root, "partly"));
    ASSERT_TRUE(file.ok());
    ASSERT_TRUE((*file)->Append("abc", 3).ok());
    ASSERT_TRUE((*file)->Sync().ok());
    ASSERT_TRUE((*file)->Append("def", 3).ok());
    ASSERT_TRUE((*file)->Close().ok());
  }
  WriteFile(&fs, JoinPath(root, "never"), "lost", false);
  WriteFile(&fs, JoinPath(root, "moved.tmp"), "kept", true);
  ASSERT_TRUE(fs.RenameFile(JoinPath(root, "moved.tmp"), JoinPath(root, "moved")).ok());
  EXPECT_EQ(Contents(base, JoinPath(root, "partly")), "abcdef");

  ASSERT_TRUE(fs.DropUnsyncedData().ok());
  EXPECT_EQ(Contents(base, JoinPath(root, "partly")), "abc");
  EXPECT_EQ(Contents(base, JoinPath(root, "never")), "");
  EXPECT_EQ(Contents(base, JoinPath(root, "moved")), "kept");
  EXPECT_EQ(Contents(base, JoinPath(root, "before")), "untouched");
}

TEST(FaultInjectingFileSystemTest, DropUnsyncedDataKeepsSyncedBytesInMemory) {
  auto base = NewMemoryFileSystem();
  ExpectDropUnsyncedKeepsSyncedBytes(base.get(), "/root");
}

TEST(FaultInjectingFileSystemTest, DropUnsyncedDataKeepsSyncedBytesOnDisk) {
  testing::ScratchDir dir;
  ExpectDropUnsyncedKeepsSyncedBytes(DefaultFileSystem(), dir.path());
}

TEST(RecordingFileSystemTest, LogsEveryReadInOrderEvenWhenMapped) {
  testing::ScratchDir dir;
  const std::string a = dir.File("a"), b = dir.File("b");
  WriteFile(DefaultFileSystem(), a, std::string(5000, 'a'), true);
  WriteFile(DefaultFileSystem(), b, std::string(5000, 'b'), true);
  RecordingFileSystem fs(DefaultFileSystem());
  FileOptions mapped;
  mapped.use_mmap = true;
  auto fa = fs.NewReadableFile(a, mapped);
  auto fb = fs.NewReadableFile(b);
  ASSERT_TRUE(fa.ok() && fb.ok());
  EXPECT_EQ((*fa)->MappedData(), nullptr);  // mapped reads must go through ReadAt to be seen
  char buf[100];
  ASSERT_TRUE((*fa)->ReadAt(0, buf, 100).ok());
  EXPECT_EQ(buf[99], 'a');
  ASSERT_TRUE((*fb)->ReadAt(4990, buf, 100).ok());
  ASSERT_TRUE((*fa)->ReadAt(100, buf, 50).ok());
  EXPECT_EQ(fs.reads(), (std::vector<ReadRecord>{{a, 0, 100}, {b, 4990, 100}, {a, 100, 50}}));
  EXPECT_EQ(fs.ReadsOf(a), (std::vector<ReadRecord>{{a, 0, 100}, {a, 100, 50}}));
  fs.Clear();
  EXPECT_TRUE(fs.reads().empty());
}

}  // namespace
}  // namespace voxstore
