// Several `voxstore query` processes on one store at once all get the answer a lone query gets
// (published store files are read-only, so readers need no coordination).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "tests/support/test_support.h"

namespace voxstore {
namespace {

TEST(ConcurrentQueryTest, ProcessesQueryingOneStoreAgreeWithALoneQuery) {
  testing::ScratchDir dir;
  const std::string bin = testing::VoxstoreBinary();
  const std::string raw = dir.File("v.raw"), store = dir.File("store");
  std::string out;
  ASSERT_EQ(testing::RunCommand(bin + " synth --kind marschner-lobb --dims 64,64,64 --type uint8 --out " + raw, &out), 0)
      << out;
  ASSERT_EQ(testing::RunCommand(bin + " ingest --dims 64,64,64 --type uint8 --input " + raw +
                                    " --store " + store, &out), 0) << out;
  const std::string query = bin + " query --store " + store + " --iso 40:200:40 --json";
  std::string alone;
  ASSERT_EQ(testing::RunCommand(query + " | grep -o '\"triangles\":[0-9]*'", &alone), 0);
  ASSERT_FALSE(alone.empty());
  // Four at once, each writing its counts to its own file; `wait` returns when all are done.
  std::string script;
  for (int i = 0; i < 4; ++i) {
    script += "(" + query + " | grep -o '\"triangles\":[0-9]*' > " + dir.File("out" + std::to_string(i)) + ") & ";
  }
  ASSERT_EQ(testing::RunCommand(script + "wait", &out), 0) << out;
  for (int i = 0; i < 4; ++i) {
    std::string counts;
    ASSERT_EQ(testing::RunCommand("cat " + dir.File("out" + std::to_string(i)), &counts), 0);
    EXPECT_EQ(counts, alone) << "process " << i;
  }
}

}  // namespace
}  // namespace voxstore
