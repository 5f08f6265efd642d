// Reads every real volume of the shared data folder through OpenVolumeSource (dims and type from
// the file name) and checks its statistics against the numbers its README.md states.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "voxstore/file_system.h"
#include "voxstore/volume_source.h"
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

bool IsNumberChar(char c) { return (c >= '0' && c <= '9') || c == '.'; }

// The number ending just before `end` / starting at `begin` (digits and '.'), if any.
std::optional<double> NumberBefore(const std::string& s, size_t end) {
  size_t begin = end;
  while (begin > 0 && IsNumberChar(s[begin - 1])) --begin;
  if (begin == end) return std::nullopt;
  return std::stod(s.substr(begin, end - begin));
}
std::optional<double> NumberAfter(const std::string& s, size_t begin, size_t* end = nullptr) {
  size_t stop = begin;
  while (stop < s.size() && IsNumberChar(s[stop])) ++stop;
  if (end != nullptr) *end = stop;
  if (stop == begin) return std::nullopt;
  return std::stod(s.substr(begin, stop - begin));
}

// "A … B, mean M" or "A … B (note), mean M".
std::optional<Range> ParseRange(const std::string& line) {
  const size_t dots = line.find(std::string(" ") + kEllipsis + " ");
  if (dots == std::string::npos) return std::nullopt;
  size_t max_end = 0;
  const std::optional<double> min = NumberBefore(line, dots);
  const std::optional<double> max = NumberAfter(line, dots + 2 + std::strlen(kEllipsis), &max_end);
  const size_t mean_at = line.find(", mean ", max_end);
  if (!min || !max || mean_at == std::string::npos) return std::nullopt;
  const std::optional<double> mean = NumberAfter(line, mean_at + 7);
  if (!mean) return std::nullopt;
  return Range{*min, *max, *mean};
}

bool ContainsNoCase(std::string text, const std::string& lower_word) {
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return std::tolower(c); });
  return text.find(lower_word) != std::string::npos;
}

// The cells of a Markdown table row "| a | b |", trimmed.
std::vector<std::string> Cells(const std::string& line) {
  std::vector<std::string> cells;
  std::istringstream in(line);
  for (std::string cell; std::getline(in, cell, '|');) {
    const size_t first = cell.find_first_not_of(' ');
    const size_t last = cell.find_last_not_of(' ');
    cells.push_back(first == std::string::npos ? "" : cell.substr(first, last - first + 1));
  }
  return cells;
}

Expected ParseReadme(const std::string& readme, const std::string& file) {
  Expected e;
  const std::string quoted = "`" + file + "`";
  for (const std::string& line : Lines(readme)) {
    if (line.rfind("| " + quoted + " |", 0) == 0) {  // | `file` | dims | type | bytes raw | ...
      const std::vector<std::string> cells = Cells(line);
      if (cells.size() > 4) e.raw_bytes = std::stoull(cells[4]);
    } else if (line.find(quoted + ": range") != std::string::npos) {
      e.range = ParseRange(line);  // per-file line of a multi-file dataset
    } else if (!e.range && ContainsNoCase(line, "range seen")) {
      e.range = ParseRange(line);
    } else if (line.find("Inside the field of view") != std::string::npos) {
      e.inside_range = ParseRange(line);
    }
    const size_t padding = line.find("Padding value ");
    if (padding != std::string::npos) {  // "Padding value P ... : N voxels"
      e.padding_value = NumberAfter(line, padding + 14);
      for (size_t at = line.find(" voxels", padding); at != std::string::npos && !e.padding_voxels;
           at = line.find(" voxels", at + 1)) {
        if (const std::optional<double> count = NumberBefore(line, at))
          e.padding_voxels = static_cast<uint64_t>(*count);
      }
    }
    const size_t zeros = line.find(" % of voxels are 0");
    if (zeros != std::string::npos && line.find('~') != std::string::npos)
      e.zero_percent = NumberBefore(line, zeros);
  }
  return e;
}

// Dataset folders named in the last column of INDEX.md's table ("| ... | `ctbunny/` |").
std::vector<std::string> IndexedFolders(const std::string& index) {
  std::vector<std::string> folders;
  for (const std::string& line : Lines(index)) {
    if (line.empty() || line[0] != '|') continue;
    std::vector<std::string> cells = Cells(line);
    while (!cells.empty() && cells.back().empty()) cells.pop_back();
    if (cells.empty()) continue;
    const std::string& last = cells.back();
    if (last.size() > 3 && last.front() == '`' && last.compare(last.size() - 2, 2, "/`") == 0) {
      folders.push_back(last.substr(1, last.size() - 3));
    }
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
