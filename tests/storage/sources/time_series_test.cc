// Time series on the command line (storage/sources/time_series.h, number_pattern.h): ranges with
// and without a stride, file names formatted like printf formats them, 4-D files expanded into
// their volumes, and malformed ranges and patterns refused in one line.
#include "storage/sources/time_series.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "storage/sources/number_pattern.h"

namespace voxstore {
namespace {

TEST(TimeSeriesTest, RangesAreInclusiveWithAnOptionalStride) {
  EXPECT_EQ(ParseTimeRange("0:3").value().Steps(), (std::vector<int64_t>{0, 1, 2, 3}));
  EXPECT_EQ(ParseTimeRange("2:9:3").value().Steps(), (std::vector<int64_t>{2, 5, 8}));
  EXPECT_EQ(ParseTimeRange("7").value().Steps(), (std::vector<int64_t>{7}));
  EXPECT_EQ(ParseTimeRange("4:4").value().Steps(), (std::vector<int64_t>{4}));
  EXPECT_EQ(ParseTimeRange("0:999999:500000").value().Steps(), (std::vector<int64_t>{0, 500000}));
  for (const char* bad : {"", ":", "1:", ":2", "1:2:3:4", "-1:2", "1:-2", "1.5:2", "x", "3:1", "0:2:0",
                          "0:1000000", "99999999999999999999:1"}) {
    auto range = ParseTimeRange(bad);
    ASSERT_FALSE(range.ok()) << bad;
    EXPECT_EQ(range.status().code(), Status::Code::kInvalidArgument) << bad;
    EXPECT_EQ(range.status().message().rfind(std::string("--timesteps '") + bad + "': ", 0), 0u)
        << range.status().message();
  }
}

TEST(TimeSeriesTest, PatternsFormatLikePrintf) {
  for (const char* text : {"run/step_%04d.nhdr", "%d.raw", "a%%b_%3u.nii", "v%i", "dir%%/%02d/x.tif"}) {
    auto pattern = ParseNumberPattern(text, "--input", "e.g.");
    ASSERT_TRUE(pattern.ok()) << text << ": " << pattern.status().message();
    for (int n : {0, 7, 42, 12345}) {
      char expected[128];
      std::snprintf(expected, sizeof(expected), text, n);
      EXPECT_EQ(pattern->Format(n), expected) << text << " " << n;
      EXPECT_EQ(pattern->Match(expected), n) << text << " " << n;
    }
  }
  EXPECT_FALSE(ParseNumberPattern("%04d", "x", "e").value().Match("12").has_value());  // width not met
  EXPECT_TRUE(HasConversion("a%d"));
  EXPECT_FALSE(HasConversion("100%%.raw"));
  EXPECT_FALSE(HasConversion("plain.nii"));
  for (const char* bad : {"none", "%d%d", "%s", "%ld", "%", "%99d"}) {
    auto pattern = ParseNumberPattern(bad, "--input", "run/step_%04d.nhdr");
    ASSERT_FALSE(pattern.ok()) << bad;
    EXPECT_EQ(pattern.status().message(), std::string("--input '") + bad +
                                              "': expected one integer conversion such as %d or %03d (e.g. "
                                              "run/step_%04d.nhdr)");
  }
}

TEST(TimeSeriesTest, APatternNamesOneFilePerStepAndA4DFileOneVolumePerStep) {
  SourceSpec spec;
  spec.path = "run/step_%03d.nhdr";
  auto files = ExpandTimeSeries(spec, ParseTimeRange("8:12:2").value());
  ASSERT_TRUE(files.ok()) << files.status().message();
  ASSERT_EQ(files->size(), 3u);
  EXPECT_EQ((*files)[0].timestep, 8);
  EXPECT_EQ((*files)[0].spec.path, "run/step_008.nhdr");
  EXPECT_EQ((*files)[2].timestep, 12);
  EXPECT_EQ((*files)[2].spec.path, "run/step_012.nhdr");
  EXPECT_EQ((*files)[2].spec.volume, 0);

  spec.path = "scan_100%%.nii.gz";
  auto volumes = ExpandTimeSeries(spec, ParseTimeRange("0:2").value());
  ASSERT_TRUE(volumes.ok());
  ASSERT_EQ(volumes->size(), 3u);
  for (int64_t t = 0; t < 3; ++t) {
    EXPECT_EQ((*volumes)[t].timestep, t);
    EXPECT_EQ((*volumes)[t].spec.volume, t);
    EXPECT_EQ((*volumes)[t].spec.path, "scan_100%%.nii.gz");
  }
  spec.path = "run/%d_%d.raw";
  EXPECT_FALSE(ExpandTimeSeries(spec, ParseTimeRange("0").value()).ok());
}

}  // namespace
}  // namespace voxstore
