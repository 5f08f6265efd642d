#include "storage/procedural/procedural_source.h"

#include <gtest/gtest.h>

#include <string>
#include <tuple>

#include "tests/storage/procedural/procedural_test_util.h"

namespace voxstore {
namespace {

using testing::ReadAllBytes;
using testing::Spec;

TEST(MakeProceduralSourceTest, ReportsShapeAndDescription) {
  auto source = MakeProceduralSource(Spec("sphere", {5, 6, 7}, ScalarType::kInt16));
  ASSERT_TRUE(source.ok()) << source.status().message();
  EXPECT_EQ((*source)->info().dims, (Dims{5, 6, 7}));
  EXPECT_EQ((*source)->info().type, ScalarType::kInt16);
  EXPECT_EQ((*source)->Describe(), "procedural sphere 5x6x7 int16 seed 1 timestep 0 of 270");
}

TEST(MakeProceduralSourceTest, RejectsUnknownKind) {
  auto source = MakeProceduralSource(Spec("torus", {8, 8, 8}));
  ASSERT_FALSE(source.ok());
  EXPECT_EQ(source.status().code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(source.status().message(),
            "procedural kind 'torus': expected one of rmi, sphere, marschner-lobb, noise");
}

TEST(MakeProceduralSourceTest, RejectsDimensionsBelowTwo) {
  auto source = MakeProceduralSource(Spec("rmi", {8, 1, 8}));
  ASSERT_FALSE(source.ok());
  EXPECT_NE(source.status().message().find("must each be at least 2"), std::string::npos);
}

TEST(MakeProceduralSourceTest, RejectsTimestepOutsideRun) {
  ProceduralSpec spec = Spec("rmi", {8, 8, 8});
  spec.timestep = 270;
  auto source = MakeProceduralSource(spec);
  ASSERT_FALSE(source.ok());
  EXPECT_EQ(source.status().message(), "procedural rmi: timestep 270 outside [0, 270)");
  spec.timestep = -1;
  EXPECT_FALSE(MakeProceduralSource(spec).ok());
  spec.timestep = 0;
  spec.timesteps = 0;
  EXPECT_FALSE(MakeProceduralSource(spec).ok());
}

TEST(MakeProceduralSourceTest, RejectsSlicesOutsideVolume) {
  auto source = MakeProceduralSource(Spec("noise", {4, 4, 4}));
  ASSERT_TRUE(source.ok());
  std::vector<char> buf(4 * 4 * 5);
  EXPECT_FALSE((*source)->ReadSlices(0, 5, buf.data()).ok());
  EXPECT_FALSE((*source)->ReadSlices(-1, 1, buf.data()).ok());
  EXPECT_TRUE((*source)->ReadSlices(3, 1, buf.data()).ok());
}

// Every kind and type: the bytes depend on the spec only, not on slab size or thread count.
class DeterminismTest : public ::testing::TestWithParam<std::tuple<std::string, ScalarType>> {};

TEST_P(DeterminismTest, SameBytesForAnySlabSizeAndThreadCount) {
  const auto& [kind, type] = GetParam();
  ProceduralSpec spec = Spec(kind, {37, 29, 41}, type, 7, 150);
  spec.threads = 1;
  const std::vector<char> reference = ReadAllBytes(spec, 0);
  for (int threads : {2, 3, 0}) {
    for (int64_t slab : {1, 5, 41}) {
      spec.threads = threads;
      EXPECT_EQ(ReadAllBytes(spec, slab), reference) << kind << " threads " << threads << " slab " << slab;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllKinds, DeterminismTest,
                         ::testing::Combine(::testing::Values("rmi", "sphere", "marschner-lobb", "noise"),
                                            ::testing::Values(ScalarType::kUint8, ScalarType::kUint16,
                                                              ScalarType::kInt16, ScalarType::kFloat32)),
                         [](const auto& param_info) {
                           std::string name = std::get<0>(param_info.param) + "_" +
                                              std::string(ScalarTypeName(std::get<1>(param_info.param)));
                           std::erase(name, '-');
                           return name;
                         });

TEST(ProceduralSeedTest, SeededKindsDifferBetweenSeeds) {
  for (const char* kind : {"rmi", "noise"}) {
    EXPECT_NE(ReadAllBytes(Spec(kind, {32, 32, 32}, ScalarType::kUint8, 1, 100)),
              ReadAllBytes(Spec(kind, {32, 32, 32}, ScalarType::kUint8, 2, 100)))
        << kind;
  }
}

TEST(ProceduralSeedTest, AnalyticKindsIgnoreSeedAndTimestep) {
  for (const char* kind : {"sphere", "marschner-lobb"}) {
    EXPECT_EQ(ReadAllBytes(Spec(kind, {16, 16, 16}, ScalarType::kUint8, 1, 0)),
              ReadAllBytes(Spec(kind, {16, 16, 16}, ScalarType::kUint8, 2, 9)))
        << kind;
  }
}

}  // namespace
}  // namespace voxstore
