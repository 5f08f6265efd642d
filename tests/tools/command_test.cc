// The voxstore command line as a user meets it (tools/command.cc, tools/commands.cc): the
// subcommand table, every subcommand's --help, and the errors of a plain single-process run.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "voxstore/file_system.h"
#include "tools/command.h"

namespace voxstore::tools {
namespace {

class CommandTest : public ::testing::Test {
 protected:
  int Run(const std::vector<std::string>& args) {
    out_.str("");
    err_.str("");
    CommandContext ctx{fs_.get(), out_, err_, false};
    return RunVoxstore(args, ctx);
  }
  std::unique_ptr<FileSystem> fs_ = NewMemoryFileSystem();
  std::ostringstream out_, err_;
};

// The --help of every subcommand and bench workload, as the user would type it.
std::vector<std::vector<std::string>> EveryHelp() {
  std::vector<std::vector<std::string>> helps = {{"--help"}, {"bench", "--help"}};
  for (const Command& c : Commands()) helps.push_back({c.name, "--help"});
  for (const char* w : {"io", "query", "balance", "render"}) helps.push_back({"bench", w, "--help"});
  return helps;
}

std::string Joined(const std::vector<std::string>& args) {
  std::string s;
  for (const auto& a : args) s += (s.empty() ? "" : " ") + a;
  return s;
}

TEST_F(CommandTest, EveryHelpExitsZeroOnStdout) {
  for (const auto& args : EveryHelp()) {
    EXPECT_EQ(Run(args), 0) << Joined(args) << ": " << err_.str();
    EXPECT_FALSE(out_.str().empty()) << Joined(args);
    EXPECT_TRUE(err_.str().empty()) << Joined(args) << ": " << err_.str();
  }
}

// Whether `help` shows a default "(=...)" with 6 or more digits after the decimal point. (A
// hand-written scan: GCC 12's libstdc++ <regex> does not build warning-free under ASan.)
bool HasLongFractionDefault(const std::string& help) {
  for (size_t at = help.find("(="); at != std::string::npos; at = help.find("(=", at + 1)) {
    const size_t end = help.find(')', at);
    const std::string value = help.substr(at + 2, end == std::string::npos ? std::string::npos : end - at - 2);
    const size_t dot = value.find('.');
    if (dot != std::string::npos && value.size() - dot - 1 >= 6 &&
        value.find_first_not_of("0123456789", dot + 1) == std::string::npos) {
      return true;
    }
  }
  return false;
}

TEST_F(CommandTest, HelpPrintsDefaultsAsTheyAreTyped) {
  // A double default printed at full precision (0.98999999999999999) is noise: no help has one.
  EXPECT_TRUE(HasLongFractionDefault("--ert arg (=0.98999999999999999)"));
  EXPECT_FALSE(HasLongFractionDefault("--ert arg (=0.99)"));
  for (const auto& args : EveryHelp()) {
    Run(args);
    EXPECT_FALSE(HasLongFractionDefault(out_.str())) << Joined(args) << ":\n" << out_.str();
  }
  ASSERT_EQ(Run({"render", "--help"}), 0);
  EXPECT_NE(out_.str().find("--ert arg (=0.99)"), std::string::npos) << out_.str();
}

TEST_F(CommandTest, TopLevelHelpNamesWhatEachSubcommandDoes) {
  ASSERT_EQ(Run({"--help"}), 0);
  const std::string help = out_.str();
  for (const Command& c : Commands()) EXPECT_NE(help.find("  " + std::string(c.name) + " "), std::string::npos) << c.name;
  std::string render_line = help.substr(help.find("  render "));
  render_line = render_line.substr(0, render_line.find('\n'));
  EXPECT_NE(render_line.find("isosurface"), std::string::npos) << render_line;
  EXPECT_NE(render_line.find("direct volume rendering"), std::string::npos) << render_line;
  // The bench line names every workload that `voxstore bench --help` lists.
  std::string bench_line = help.substr(help.find("  bench "));
  bench_line = bench_line.substr(0, bench_line.find('\n'));
  ASSERT_EQ(Run({"bench", "--help"}), 0);
  std::istringstream workloads(out_.str());
  std::string line;
  std::getline(workloads, line);  // usage
  while (std::getline(workloads, line)) {
    const std::string name = line.substr(2, line.find(' ', 2) - 2);
    EXPECT_NE(bench_line.find(name), std::string::npos) << bench_line << " lacks " << name;
  }
}

TEST_F(CommandTest, SingleProcessQueryErrorsDoNotNameARank) {
  ASSERT_EQ(Run({"synth", "--kind", "sphere", "--dims", "17,17,17", "--type", "uint8", "--out", "v.raw"}), 0)
      << err_.str();
  ASSERT_EQ(Run({"ingest", "--input", "v.nhdr", "--store", "s", "--timestep", "0"}), 0) << err_.str();
  ASSERT_EQ(Run({"query", "--store", "s", "--timestep", "0", "--iso", "100", "--io", "buffered"}), 0) << err_.str();
  EXPECT_EQ(Run({"query", "--store", "s", "--timestep", "3", "--iso", "100", "--io", "buffered"}), 1);
  const std::string err = err_.str();
  EXPECT_EQ(err.rfind("voxstore query: ", 0), 0u) << err;
  EXPECT_EQ(err.find("rank"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
}

}  // namespace
}  // namespace voxstore::tools
