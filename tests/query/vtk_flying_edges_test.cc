// Checks voxstore's marching cubes against VTK's vtkFlyingEdges3D (DESIGN.md: triangle and vertex
// counts must match FE's), through bench/vtk_flying_edges_check.py run by a Python that can import
// vtk. Skipped, with a message, where there is none.
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "query/isosurface.h"
#include "query/marching_cubes.h"
#include "voxstore/query.h"
#include "storage/base/endian.h"
#include "tests/query/reference_marching_cubes.h"
#include "tests/query/test_volumes.h"
#include "tests/support/test_support.h"

namespace voxstore::query {
namespace {

using testing::Volume;

std::string Quote(const std::string& s) { return "'" + s + "'"; }

// Runs the check script with `args`; skips the test when vtk cannot be imported.
class VtkFlyingEdgesTest : public ::testing::Test {
 public:
  void SetUp() override {
    std::string output;
    if (voxstore::testing::RunCommand(Quote(VOXSTORE_VTK_PYTHON) + " -c 'import vtk'", &output) != 0) {
      GTEST_SKIP() << VOXSTORE_VTK_PYTHON << " cannot import vtk (install python3-vtk9): " << output;
    }
  }
  std::string RunScript(const std::string& args) {
    std::string output;
    const int rc = voxstore::testing::RunCommand(
        Quote(VOXSTORE_VTK_PYTHON) + " " + Quote(VOXSTORE_VTK_SCRIPT) + " " + args, &output);
    EXPECT_EQ(rc, 0) << output;
    return output;
  }
};

int EdgeOfDoubledPoint(const std::array<int, 3>& p) {
  for (int e = 0; e < 12; ++e) {
    const auto& a = kCubeCorners[kCubeEdges[e][0]];
    const auto& b = kCubeCorners[kCubeEdges[e][1]];
    if (a[0] + b[0] == p[0] && a[1] + b[1] == p[1] && a[2] + b[2] == p[2]) return e;
  }
  return -1;
}

// Directed sides used by one triangle only: the loops the surface draws on the cube's faces.
using Outline = std::set<std::pair<int, int>>;
Outline OutlineOf(const std::vector<std::array<int, 3>>& triangles) {
  std::map<std::pair<int, int>, int> uses;
  for (const auto& t : triangles) {
    for (int k = 0; k < 3; ++k) ++uses[{t[k], t[(k + 1) % 3]}];
  }
  Outline outline;
  for (const auto& [side, n] : uses) {
    if (!uses.contains({side.second, side.first})) outline.insert(side);
  }
  return outline;
}

TEST_F(VtkFlyingEdgesTest, EveryCubeCaseHasVtksLoopsOrientationAndTriangleCount) {
  const nlohmann::json vtk_cases = nlohmann::json::parse(RunScript("--cases"))["cases"];
  ASSERT_EQ(vtk_cases.size(), 256u);
  const MarchingCubesTable& table = GetMarchingCubesTable();
  for (int c = 0; c < 256; ++c) {
    std::vector<std::array<int, 3>> theirs, ours;
    for (const auto& triangle : vtk_cases[c]) {
      std::array<int, 3> edges;
      for (int k = 0; k < 3; ++k) edges[k] = EdgeOfDoubledPoint(triangle[k].get<std::array<int, 3>>());
      theirs.push_back(edges);
    }
    for (int t = 0; t < table[c].count; ++t) {
      ours.push_back({table[c].triangles[t][0], table[c].triangles[t][1], table[c].triangles[t][2]});
    }
    EXPECT_EQ(ours.size(), theirs.size()) << "case " << c;
    EXPECT_EQ(OutlineOf(ours), OutlineOf(theirs)) << "case " << c;
  }
}

template <typename T>
std::string WriteRaw(const Volume<T>& volume, const std::string& path) {
  std::string bytes(volume.values.size() * sizeof(T), '\0');
  for (size_t i = 0; i < volume.values.size(); ++i) StoreLE(bytes.data() + i * sizeof(T), volume.values[i]);
  std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path;
}

// Our counts (metacell path, m = 8, and the brute-force oracle) against FE's, for every isovalue.
template <typename T>
void CompareCounts(VtkFlyingEdgesTest* test, const Volume<T>& volume, const std::vector<double>& isos,
                   const std::string& type_name) {
  voxstore::testing::ScratchDir dir;
  const std::string raw = WriteRaw(volume, dir.File("volume.raw"));
  std::ostringstream args;
  args << "--raw " << Quote(raw) << " --dims " << volume.dims.x << "," << volume.dims.y << "," << volume.dims.z
       << " --type " << type_name;
  for (double iso : isos) args << " --iso " << iso;
  std::istringstream lines(test->RunScript(args.str()));
  const testing::Records records = testing::EncodeRecords(volume, 8);
  for (double iso : isos) {
    std::string line;
    ASSERT_TRUE(std::getline(lines, line)) << "no line for iso " << iso;
    const nlohmann::json fe = nlohmann::json::parse(line);
    SCOPED_TRACE(type_name + " " + DimsToString(volume.dims) + " iso " + std::to_string(iso));
    CountingMeshSink ours;
    ASSERT_TRUE(ExtractIsosurface<T>(records.bytes.data(), records.count, MetacellGrid(volume.dims, 8), iso, {}, &ours,
                                     nullptr)
                    .ok());
    EXPECT_EQ(ours.triangles(), fe["triangles"].get<uint64_t>());
    EXPECT_EQ(ours.vertices(), fe["vertices"].get<uint64_t>());
    const Mesh reference = testing::ReferenceMarchingCubes(volume, iso);
    EXPECT_EQ(reference.triangle_count(), ours.triangles());
    EXPECT_EQ(reference.vertex_count(), ours.vertices());
    EXPECT_GT(ours.triangles(), 0u);
  }
}

TEST_F(VtkFlyingEdgesTest, Uint8CountsMatchWithIntegerIsovaluesEqualToData) {
  CompareCounts(this, testing::RandomVolume<uint8_t>({23, 17, 19}, 21, 0, 1, 6), {1, 2, 3, 4, 5}, "uint8");
  CompareCounts(this, testing::RandomVolume<uint8_t>({2, 30, 9}, 22, 10, 20, 4), {30, 50, 55}, "uint8");
}

TEST_F(VtkFlyingEdgesTest, Uint16CountsMatch) {
  CompareCounts(this, testing::RandomVolume<uint16_t>({20, 25, 15}, 23, 0, 10000, 7), {10000, 25000, 30000, 60000},
                "uint16");
}

TEST_F(VtkFlyingEdgesTest, Int16CountsMatch) {
  CompareCounts(this, testing::RandomVolume<int16_t>({17, 9, 26}, 24, -300, 100, 7), {-200, 0, 150}, "int16");
}

TEST_F(VtkFlyingEdgesTest, FloatCountsMatch) {
  CompareCounts(this, testing::RandomVolume<float>({19, 21, 18}, 25, -1, 0.125, 17), {0, 0.125, 0.3, -0.5}, "float32");
  CompareCounts(this, testing::SphereVolume({40, 41, 39}, {19.6, 20.3, 18.9}, 15), {0, 2.5}, "float32");
}

}  // namespace
}  // namespace voxstore::query
