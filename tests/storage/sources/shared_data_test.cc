// Reads every real volume of the shared data folder through OpenVolumeSource (dims and type from
// the file name) and checks its statistics against the numbers its README.md states.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "storage/file_system.h"
#include "storage/volume_source.h"
#include "tests/support/test_support.h"

namespace voxstore {
namespace {

const char kEllipsis[] = "\xe2\x80\xa6";  // "…" as the READMEs write ranges

struct Range {
  double min = 0, max = 0, mean = 0;
};

// What a README says about one file.
struct Expected {
  std::optional<uint64_t> raw_bytes;    // the Files table's "bytes raw"
  std::optional<Range> range;           // whole file
  std::optional<double> padding_value;  // "Padding value P ... : N voxels"
  std::optional<uint64_t> padding_voxels;
  std::optional<Range> inside_range;   // "Inside the field of view: A … B, mean M" (padding excluded)
  std::optional<double> zero_percent;  // "~P % of voxels are 0"
};

struct Stats {
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
  double sum = 0;
  uint64_t count = 0;
  void Add(double v) {
    min = std::min(min, v);
    max = std::max(max, v);
    sum += v;
    ++count;
  }
  double mean() const { return sum / static_cast<double>(count); }
};

// The text's lines, with indented continuation lines of a list item joined to the item.
std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (!lines.empty() && line.rfind("  ", 0) == 0 && lines.back().rfind("- ", 0) == 0) {
      lines.back() += line.substr(1);
    } else {
      lines.push_back(line);
    }
  }
  return lines;
}

std::optional<Range> ParseRange(const std::string& line) {
  static const std::regex kRange(std::string("([0-9.]+) ") + kEllipsis +
                                 " ([0-9.]+)( \\([^)]*\\))?, mean ([0-9.]+)");
  std::smatch m;
  if (!std::regex_search(line, m, kRange)) return std::nullopt;
  return Range{std::stod(m[1]), std::stod(m[2]), std::stod(m[4])};
}

bool ContainsNoCase(std::string text, const std::string& lower_word) {
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return std::tolower(c); });
  return text.find(lower_word) != std::string::npos;
}

Expected ParseReadme(const std::string& readme, const std::string& file) {
  Expected e;
  const std::string quoted = "`" + file + "`";
  std::smatch m;
  for (const std::string& line : Lines(readme)) {
    if (line.rfind("| " + quoted + " |", 0) == 0) {  // | `file` | dims | type | bytes raw | ...
      static const std::regex kRow("^\\|[^|]*\\|[^|]*\\|[^|]*\\| *([0-9]+) *\\|");
      if (std::regex_search(line, m, kRow)) e.raw_bytes = std::stoull(m[1]);
    } else if (line.find(quoted + ": range") != std::string::npos) {
      e.range = ParseRange(line);  // per-file line of a multi-file dataset
    } else if (!e.range && ContainsNoCase(line, "range seen")) {
      e.range = ParseRange(line);
    } else if (line.find("Inside the field of view") != std::string::npos) {
      e.inside_range = ParseRange(line);
    }
    static const std::regex kPadding("Padding value ([0-9]+).*: ([0-9]+) voxels");
    if (std::regex_search(line, m, kPadding)) {
      e.padding_value = std::stod(m[1]);
      e.padding_voxels = std::stoull(m[2]);
    }
    static const std::regex kZeros("~([0-9.]+) % of voxels are 0");
    if (std::regex_search(line, m, kZeros)) e.zero_percent = std::stod(m[1]);
  }
  return e;
}

// Dataset folders named in INDEX.md's table ("| ... | `ctbunny/` |").
std::vector<std::string> IndexedFolders(const std::string& index) {
  static const std::regex kFolder("`([A-Za-z0-9_.-]+)/` *\\|\\s*$");
  std::vector<std::string> folders;
  std::smatch m;
  for (const std::string& line : Lines(index)) {
    if (std::regex_search(line, m, kFolder)) folders.push_back(m[1]);
  }
  return folders;
}

void CheckRange(const char* what, const Stats& got, const Range& want) {
  EXPECT_EQ(got.min, want.min) << what << " min";
  EXPECT_EQ(got.max, want.max) << what << " max";
  EXPECT_NEAR(got.mean(), want.mean, 0.0006) << what << " mean (README rounds to 3 decimals)";
}

void CheckFile(FileSystem* fs, const std::string& path, const Expected& want) {
  SourceSpec spec;
  spec.path = path;
  auto source = OpenVolumeSource(fs, spec);
  ASSERT_TRUE(source.ok()) << source.status().message();
  const VolumeInfo info = (*source)->info();
  if (want.raw_bytes) {
    EXPECT_EQ(static_cast<uint64_t>(info.TotalBytes()), *want.raw_bytes);
  }
  ASSERT_TRUE(want.range.has_value()) << "README states no value range";

  Stats all, inside;
  uint64_t padding = 0, zeros = 0;
  const int64_t kSlab = 16;
  std::vector<char> buf(static_cast<size_t>(kSlab * info.SliceBytes()));
  for (int64_t z = 0; z < info.dims.z; z += kSlab) {
    const int64_t count = std::min(kSlab, info.dims.z - z);
    ASSERT_TRUE((*source)->ReadSlices(z, count, buf.data()).ok());
    VisitScalarType(info.type, [&]<typename T>() {
      const T* v = reinterpret_cast<const T*>(buf.data());
      const int64_t n = count * info.dims.SliceVoxels();
      for (int64_t i = 0; i < n; ++i) {
        const double x = static_cast<double>(v[i]);
        all.Add(x);
        zeros += x == 0;
        if (want.padding_value && x == *want.padding_value) {
          ++padding;
        } else {
          inside.Add(x);
        }
      }
    });
  }
  EXPECT_EQ(all.count, static_cast<uint64_t>(info.dims.Voxels()));
  CheckRange("whole file", all, *want.range);
  if (want.padding_voxels) {
    EXPECT_EQ(padding, *want.padding_voxels);
  }
  if (want.inside_range) CheckRange("without padding", inside, *want.inside_range);
  if (want.zero_percent) {
    EXPECT_NEAR(100.0 * static_cast<double>(zeros) / static_cast<double>(all.count), *want.zero_percent, 0.5);
  }
}

TEST(SharedDataTest, EveryIndexedVolumeMatchesItsReadme) {
  const std::optional<std::string> root = testing::SharedDataDir();
  if (!root) GTEST_SKIP() << "shared data folder not found (set VOXSTORE_SHARED_DATA)";
  FileSystem* fs = DefaultFileSystem();
  auto index = ReadFileToString(fs, JoinPath(*root, "INDEX.md"));
  ASSERT_TRUE(index.ok()) << index.status().message();
  const std::vector<std::string> folders = IndexedFolders(*index);
  ASSERT_FALSE(folders.empty()) << "INDEX.md lists no dataset folder";
  int files = 0;
  for (const std::string& folder : folders) {
    const std::string dir = JoinPath(*root, folder);
    auto readme = ReadFileToString(fs, JoinPath(dir, "README.md"));
    ASSERT_TRUE(readme.ok()) << readme.status().message();
    auto names = fs->ListDir(dir);
    ASSERT_TRUE(names.ok()) << names.status().message();
    for (const std::string& name : *names) {
      if (name.size() < 8 || name.compare(name.size() - 8, 8, ".raw.zst") != 0) continue;
      SCOPED_TRACE(folder + "/" + name);
      CheckFile(fs, JoinPath(dir, name), ParseReadme(*readme, name));
      ++files;
    }
  }
  EXPECT_GE(files, static_cast<int>(folders.size()));
}

}  // namespace
}  // namespace voxstore
