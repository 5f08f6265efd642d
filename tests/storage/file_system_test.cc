#include "voxstore/file_system.h"

#include "storage/base/aligned_buffer.h"

#include <gtest/gtest.h>

#include "tests/support/test_support.h"

namespace voxstore {
namespace {

// Runs the same behavioural checks against the POSIX and the in-memory file system.
void ExerciseFileSystem(FileSystem* fs, const std::string& root) {
  ASSERT_TRUE(fs->CreateDirs(JoinPath(root, "a/b")).ok());
  EXPECT_TRUE(fs->IsDirectory(JoinPath(root, "a/b")));
  const std::string path = JoinPath(root, "a/b/data");
  {
    auto file = fs->NewWritableFile(path);
    ASSERT_TRUE(file.ok()) << file.status().message();
    std::string payload(10000, 'x');
    ASSERT_TRUE((*file)->Append(payload.data(), payload.size()).ok());
    ASSERT_TRUE((*file)->Append("end", 3).ok());
    ASSERT_TRUE((*file)->Sync().ok());
    ASSERT_TRUE((*file)->Close().ok());
  }
  auto size = fs->GetFileSize(path);
  ASSERT_TRUE(size.ok());
  EXPECT_EQ(*size, 10003u);
  auto file = fs->NewReadableFile(path);
  ASSERT_TRUE(file.ok());
  char buf[8] = {};
  auto n = (*file)->ReadAt(9998, buf, sizeof buf);
  ASSERT_TRUE(n.ok());
  EXPECT_EQ(*n, 5u);
  EXPECT_EQ(std::string(buf, 5), "xxend");

  ASSERT_TRUE(WriteFileAtomically(fs, JoinPath(root, "a/meta"), "hello").ok());
  auto text = ReadFileToString(fs, JoinPath(root, "a/meta"));
  ASSERT_TRUE(text.ok());
  EXPECT_EQ(*text, "hello");
  EXPECT_FALSE(fs->FileExists(JoinPath(root, "a/meta.tmp")));
  auto names = fs->ListDir(JoinPath(root, "a"));
  ASSERT_TRUE(names.ok());
  EXPECT_EQ(*names, (std::vector<std::string>{"b", "meta"}));

  auto missing = fs->NewReadableFile(JoinPath(root, "nope"));
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), Status::Code::kNotFound);
  EXPECT_NE(missing.status().message().find("nope"), std::string::npos);
}

TEST(FileSystemTest, PosixBehavesAsSpecified) {
  testing::ScratchDir dir;
  ExerciseFileSystem(DefaultFileSystem(), dir.path());
}

TEST(FileSystemTest, MemoryBehavesAsSpecified) {
  auto fs = NewMemoryFileSystem();
  ExerciseFileSystem(fs.get(), "/root");
}

TEST(FileSystemTest, DirectIoRoundTripsUnalignedSizes) {
  testing::ScratchDir dir;
  FileSystem* fs = DefaultFileSystem();
  const std::string path = dir.File("direct");
  std::string payload(3 * 4096 + 123, '\0');
  for (size_t i = 0; i < payload.size(); ++i) payload[i] = static_cast<char>(i * 7);
  {
    auto file = fs->NewWritableFile(path, FileOptions{.direct_io = true});
    ASSERT_TRUE(file.ok());
    ASSERT_TRUE((*file)->Append(payload.data(), payload.size()).ok());
    ASSERT_TRUE((*file)->Close().ok());
  }
  for (FileOptions options : {FileOptions{.direct_io = true}, FileOptions{.use_mmap = true}}) {
    auto file = fs->NewReadableFile(path, options);
    ASSERT_TRUE(file.ok());
    const size_t a = (*file)->alignment();
    AlignedBuffer buf(AlignUp(payload.size(), a), std::max<size_t>(a, 64));
    auto n = (*file)->ReadAt(0, buf.data(), buf.size());
    ASSERT_TRUE(n.ok()) << n.status().message();
    ASSERT_EQ(*n, payload.size());
    EXPECT_EQ(std::string(buf.data(), *n), payload);
  }
}

}  // namespace
}  // namespace voxstore
