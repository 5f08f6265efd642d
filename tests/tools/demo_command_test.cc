// `voxstore demo` as users run it (the built binary): every step succeeds and is echoed, and its
// cluster step either runs 2 ranks under the real mpirun — per-rank statistics, the balance line,
// the image times, and two mesh pieces that hold the single-process mesh's triangles — or says in
// one line why it is skipped.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "query/ply_reader.h"
#include "tests/support/test_support.h"
#include "tests/tools/cluster/mpirun.h"

namespace voxstore {
namespace {

size_t Triangles(const std::string& path) {
  auto mesh = query::ReadPly(DefaultFileSystem(), path);
  EXPECT_TRUE(mesh.ok()) << mesh.status().message();
  return mesh.ok() ? mesh->triangle_count() : 0;
}

bool Contains(const std::string& out, const std::string& what) { return out.find(what) != std::string::npos; }

TEST(DemoCommandTest, RunsEveryStepAndTheClusterStepWhenMpirunIsThere) {
  testing::ScratchDir dir;
  std::string out;
  // Open MPI does not free its allocations at exit: no leak checks in a sanitizer build (mpirun.h).
  const int status = testing::RunCommand("ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0 timeout 300 " +
                                             testing::VoxstoreBinary() + " demo --dims 40,40,36 --timesteps 2 --dir " +
                                             dir.path() + " 2>&1",
                                         &out);
  ASSERT_EQ(status, 0) << out;
  for (const char* step : {"$ voxstore synth", "$ voxstore ingest", "$ voxstore info", "$ voxstore query",
                           "$ voxstore render", "voxstore demo: done",
                           "voxstore demo: explore the store in a web browser: voxstore serve --store "}) {
    EXPECT_TRUE(Contains(out, step)) << step << "\n" << out;
  }
  const std::string single = dir.File("rmi_iso128.ply");
  ASSERT_GT(Triangles(single), 0u);

  if (const std::string why = testing::MpirunUnavailable(); !why.empty()) {
    EXPECT_TRUE(Contains(out, "voxstore demo: skipping the 2-rank cluster run: ")) << out;
    EXPECT_FALSE(std::filesystem::exists(dir.File("rmi_iso128_2ranks.0.ply")));
    return;
  }
  for (const char* line : {"--partitions 2", "mpirun -np 2 ", "  rank 0: ", "  rank 1: ",
                           "  balance: max - min active metacells", ", rasterization ", ", compositing ",
                           "voxstore demo: the union of the pieces has "}) {
    EXPECT_TRUE(Contains(out, line)) << line << "\n" << out;
  }
  const size_t pieces = Triangles(dir.File("rmi_iso128_2ranks.0.ply")) + Triangles(dir.File("rmi_iso128_2ranks.1.ply"));
  EXPECT_EQ(pieces, Triangles(single));
  EXPECT_TRUE(Contains(out, "has " + std::to_string(pieces) + " triangles, the single-process mesh " + single + " has " +
                                std::to_string(pieces) + ": equal"))
      << out;
  EXPECT_TRUE(std::filesystem::exists(dir.File("rmi_iso128_2ranks.ply.pieces.json")));
  EXPECT_GT(std::filesystem::file_size(dir.File("rmi_iso128_2ranks.png")), 0u);
}

}  // namespace
}  // namespace voxstore
