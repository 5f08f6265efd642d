#include "storage/sources/slice_stack_source.h"

#include <gtest/gtest.h>

#include "tests/storage/sources/source_test_util.h"
#include "tests/support/test_support.h"

namespace voxstore {
namespace {

using testing::FailsWith;
using testing::ReadsVolume;

Result<std::unique_ptr<VolumeSource>> Open(FileSystem* fs, const std::string& dir, const std::string& pattern,
                                           const RawLayout& layout) {
  SourceSpec spec;
  spec.path = dir;
  spec.slice_pattern = pattern;
  spec.raw = layout;
  return OpenVolumeSource(fs, spec);
}

RawLayout Layout(ScalarType type, Endian endian = Endian::kLittle, uint64_t header = 0) {
  RawLayout layout;
  layout.dims = Dims{6, 4, 0};
  layout.type = type;
  layout.endian = endian;
  layout.header_bytes = header;
  layout.spacing = {1.0, 1.0, 2.0};
  return layout;
}

// Writes one slice per number in `numbers` (named by `name_of`) and returns the native volume in
// numeric order.
template <typename NameOf>
std::string WriteStack(FileSystem* fs, const std::vector<int>& numbers, NameOf name_of,
                       const RawLayout& layout) {
  const size_t slice_voxels = static_cast<size_t>(layout.dims->x * layout.dims->y);
  const size_t slice_bytes = slice_voxels * ScalarSize(*layout.type);
  const std::string native = testing::MakeSamples(
      *layout.type, Dims{layout.dims->x, layout.dims->y, static_cast<int64_t>(numbers.size())});
  for (size_t i = 0; i < numbers.size(); ++i) {
    const std::string slice = native.substr(i * slice_bytes, slice_bytes);
    testing::WriteFile(
        fs, "stack/" + name_of(numbers[i]),
        std::string(layout.header_bytes, 'h') + testing::EncodeSamples(slice, *layout.type, layout.endian));
  }
  return native;
}

std::string CtHeadName(int n) { return std::string("CThead.").append(std::to_string(n)); }

TEST(SliceStackSourceTest, RoundTripsEveryTypeEndiannessAndHeaderInNumericOrderWithGaps) {
  const std::vector<int> numbers = {1, 2, 3, 5, 9, 10, 11, 100};  // lexicographic order would differ
  for (ScalarType type : testing::kAllTypes) {
    for (Endian endian : {Endian::kLittle, Endian::kBig}) {
      for (uint64_t header : {uint64_t{0}, uint64_t{19}}) {
        SCOPED_TRACE(std::string(ScalarTypeName(type)) + (endian == Endian::kBig ? " big" : " little") +
                     " header " + std::to_string(header));
        auto fs = NewMemoryFileSystem();
        const RawLayout layout = Layout(type, endian, header);
        const std::string native = WriteStack(fs.get(), numbers, CtHeadName, layout);
        auto source = Open(fs.get(), "stack", "CThead.%d", layout);
        ASSERT_TRUE(source.ok()) << source.status().message();
        EXPECT_EQ((*source)->info().dims, (Dims{6, 4, 8}));
        EXPECT_EQ((*source)->info().type, type);
        EXPECT_EQ((*source)->info().spacing, layout.spacing);
        EXPECT_EQ((*source)->Describe(), "slice stack stack/CThead.%d (8 slices)");
        EXPECT_TRUE(ReadsVolume(source->get(), native));
      }
    }
  }
}

TEST(SliceStackSourceTest, KeepsOnlyNamesThePatternProduces) {
  auto fs = NewMemoryFileSystem();
  const RawLayout layout = Layout(ScalarType::kUint16);
  auto padded = [](int n) {
    std::string digits = std::to_string(n);
    return std::string(digits.size() < 3 ? 3 - digits.size() : 0, '0') + digits + ".raw";
  };
  const std::string native = WriteStack(fs.get(), {0, 1, 7, 42, 1000}, padded, layout);
  // Names "%03d.raw" cannot produce, and files of the wrong size that must therefore be ignored.
  for (const char* other :
       {"01.raw", "0042.raw", "abc.raw", "007.raw.bak", "x007.raw", "-01.raw", "notes.txt"}) {
    testing::WriteFile(fs.get(), std::string("stack/") + other, "x");
  }
  auto source = Open(fs.get(), "stack", "%03d.raw", layout);
  ASSERT_TRUE(source.ok()) << source.status().message();
  EXPECT_EQ((*source)->info().dims.z, 5);
  EXPECT_TRUE(ReadsVolume(source->get(), native));
}

TEST(SliceStackSourceTest, ReadsThroughThePosixFileSystem) {
  testing::ScratchDir dir;
  const RawLayout layout = Layout(ScalarType::kInt16, Endian::kBig);
  const size_t slice_bytes = 6 * 4 * 2;
  const std::string native = testing::MakeSamples(ScalarType::kInt16, Dims{6, 4, 3});
  for (int i = 0; i < 3; ++i) {
    testing::WriteFile(
        DefaultFileSystem(), dir.File(std::string("s").append(std::to_string(i + 1)).append(".img")),
        testing::EncodeSamples(native.substr(static_cast<size_t>(i) * slice_bytes, slice_bytes),
                               ScalarType::kInt16, Endian::kBig));
  }
  auto source = Open(DefaultFileSystem(), dir.path(), "s%d.img", layout);
  ASSERT_TRUE(source.ok()) << source.status().message();
  EXPECT_TRUE(ReadsVolume(source->get(), native));
}

TEST(SliceStackSourceTest, ASliceOfTheWrongSizeIsNamed) {
  auto fs = NewMemoryFileSystem();
  const RawLayout layout = Layout(ScalarType::kUint16, Endian::kLittle, 4);
  WriteStack(fs.get(), {1, 2, 3}, CtHeadName, layout);
  testing::WriteFile(fs.get(), "stack/CThead.2", std::string(30, '\0'));
  EXPECT_TRUE(FailsWith(Open(fs.get(), "stack", "CThead.%d", layout).status(),
                        {"stack/CThead.2", "size 30 bytes", "expected 52", "6x4 uint16", "4 header bytes"}));
}

TEST(SliceStackSourceTest, NoMatchingFileIsAnError) {
  auto fs = NewMemoryFileSystem();
  const RawLayout layout = Layout(ScalarType::kUint8);
  WriteStack(fs.get(), {1, 2}, CtHeadName, layout);
  const Status status = Open(fs.get(), "stack", "slice%04d.raw", layout).status();
  EXPECT_TRUE(FailsWith(status, {"stack", "no file matches", "slice%04d.raw"}));
  EXPECT_EQ(status.code(), Status::Code::kNotFound);
}

TEST(SliceStackSourceTest, BadPatternsAndLayoutsAreErrors) {
  auto fs = NewMemoryFileSystem();
  const RawLayout layout = Layout(ScalarType::kUint8);
  WriteStack(fs.get(), {1, 2, 3}, CtHeadName, layout);
  for (const char* pattern : {"CThead", "CThead.%s", "%d_%d", "%", "sub/%d", "%-3d"}) {
    EXPECT_TRUE(FailsWith(Open(fs.get(), "stack", pattern, layout).status(), {"slice pattern", pattern}))
        << pattern;
  }
  RawLayout no_type = layout;
  no_type.type.reset();
  EXPECT_TRUE(FailsWith(Open(fs.get(), "stack", "CThead.%d", no_type).status(), {"stack", "type"}));
  RawLayout no_dims = layout;
  no_dims.dims.reset();
  EXPECT_TRUE(FailsWith(Open(fs.get(), "stack", "CThead.%d", no_dims).status(), {"stack", "dims"}));
  RawLayout wrong_z = layout;
  wrong_z.dims->z = 4;
  EXPECT_TRUE(
      FailsWith(Open(fs.get(), "stack", "CThead.%d", wrong_z).status(), {"stack", "4 slices", "matches 3"}));
  EXPECT_TRUE(FailsWith(Open(fs.get(), "nowhere", "CThead.%d", layout).status(), {"nowhere"}));
}

TEST(SliceStackSourceTest, ALiteralPercentIsAllowed) {
  auto fs = NewMemoryFileSystem();
  const RawLayout layout = Layout(ScalarType::kUint8);
  const std::string native = WriteStack(
      fs.get(), {4, 5}, [](int n) { return std::string("100%_").append(std::to_string(n)); }, layout);
  auto source = Open(fs.get(), "stack", "100%%_%d", layout);
  ASSERT_TRUE(source.ok()) << source.status().message();
  EXPECT_TRUE(ReadsVolume(source->get(), native));
}

}  // namespace
}  // namespace voxstore
