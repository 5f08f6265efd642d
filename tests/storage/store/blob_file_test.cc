#include "storage/store/blob_file.h"

#include <gtest/gtest.h>

#include <random>

#include "storage/testing_file_system.h"

namespace voxstore {
namespace {

const char kPath[] = "/s/index";

class BlobFileTest : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(fs_->CreateDirs("/s").ok()); }
  void Put(const std::string& bytes) {
    auto file = fs_->NewWritableFile(kPath);
    ASSERT_TRUE(file.ok());
    ASSERT_TRUE((*file)->Append(bytes.data(), bytes.size()).ok());
    ASSERT_TRUE((*file)->Close().ok());
  }
  std::string Error() {
    auto r = ReadBlobFile(fs_.get(), kPath, "citree");
    return r.ok() ? "" : r.status().message();
  }
  std::unique_ptr<FileSystem> fs_ = NewMemoryFileSystem();
};

TEST_F(BlobFileTest, RoundTripsAnyPayload) {
  std::mt19937 rng(1);
  for (size_t size : {size_t{0}, size_t{1}, size_t{100000}}) {
    std::string payload(size, '\0');
    for (char& c : payload) c = static_cast<char>(rng());
    ASSERT_TRUE(WriteBlobFile(fs_.get(), kPath, "citree", payload).ok());
    auto got = ReadBlobFile(fs_.get(), kPath, "citree");
    ASSERT_TRUE(got.ok()) << got.status().message();
    EXPECT_EQ(*got, payload);
  }
}

TEST_F(BlobFileTest, KindMustMatch) {
  ASSERT_TRUE(WriteBlobFile(fs_.get(), kPath, "bidx", "x").ok());
  EXPECT_EQ(Error(), "/s/index: holds a 'bidx' blob, expected 'citree'");
  EXPECT_FALSE(WriteBlobFile(fs_.get(), kPath, "", "x").ok());
  EXPECT_FALSE(WriteBlobFile(fs_.get(), kPath, "much-too-long", "x").ok());
  EXPECT_FALSE(WriteBlobFile(fs_.get(), kPath, "a b", "x").ok());
}

TEST_F(BlobFileTest, EveryTruncationIsNamed) {
  ASSERT_TRUE(WriteBlobFile(fs_.get(), kPath, "citree", std::string(40, 'p')).ok());
  auto bytes = ReadFileToString(fs_.get(), kPath);
  ASSERT_TRUE(bytes.ok());
  ASSERT_EQ(bytes->size(), 88u);
  for (size_t n = 0; n < bytes->size(); ++n) {
    Put(bytes->substr(0, n));
    std::string want = n < 8    ? "/s/index: not a voxstore blob file (bad magic)"
                       : n < 48 ? "/s/index: truncated (header needs 48 bytes, file has " + std::to_string(n) + ")"
                                : "/s/index: truncated (header says 40 payload bytes, file has " +
                                      std::to_string(n - 48) + ")";
    EXPECT_EQ(Error(), want);
  }
  Put(*bytes + "x");
  EXPECT_EQ(Error(), "/s/index: oversized (header says 40 payload bytes, file has 41)");
}

TEST_F(BlobFileTest, EveryBitFlipIsNamed) {
  ASSERT_TRUE(WriteBlobFile(fs_.get(), kPath, "citree", std::string(40, 'p')).ok());
  FaultInjectingFileSystem faulty(fs_.get());
  for (uint64_t offset = 0; offset < 88; ++offset) {
    faulty.ClearFaults();
    faulty.FlipBit(kPath, offset, static_cast<int>(offset % 8));
    auto r = ReadBlobFile(&faulty, kPath, "citree");
    ASSERT_FALSE(r.ok()) << offset;
    const std::string want = offset < 8    ? "/s/index: not a voxstore blob file (bad magic)"
                             : offset < 48 ? "/s/index: blob header checksum mismatch"
                                           : "/s/index: blob checksum mismatch";
    EXPECT_EQ(r.status().message(), want) << offset;
  }
}

TEST_F(BlobFileTest, MissingFileIsNotFound) {
  auto r = ReadBlobFile(fs_.get(), "/s/nope", "citree");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), Status::Code::kNotFound);
  EXPECT_NE(r.status().message().find("/s/nope"), std::string::npos);
}

}  // namespace
}  // namespace voxstore
