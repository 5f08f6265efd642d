#include "storage/sources/time_series.h"

#include <charconv>
#include <string_view>

#include "storage/sources/number_pattern.h"

namespace voxstore {
namespace {

constexpr int64_t kMaxTimestep = 999999;  // Store::Ingest's limit

bool ParseCount(std::string_view text, int64_t* out) {
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), *out);
  return !text.empty() && ec == std::errc() && end == text.data() + text.size();
}

}  // namespace

std::vector<int64_t> TimeRange::Steps() const {
  std::vector<int64_t> steps;
  for (int64_t t = first; t <= last; t += stride) steps.push_back(t);
  return steps;
}

Result<TimeRange> ParseTimeRange(const std::string& text) {
  const auto bad = [&](const std::string& why) {
    return Status::InvalidArgument("--timesteps '" + text + "': " + why);
  };
  std::vector<std::string_view> parts;
  std::string_view rest(text);
  for (size_t colon; (colon = rest.find(':')) != std::string_view::npos; rest.remove_prefix(colon + 1)) {
    parts.push_back(rest.substr(0, colon));
  }
  parts.push_back(rest);
  int64_t values[3] = {0, 0, 1};
  if (parts.size() > 3) return bad("expected A:B (A to B inclusive) or A:B:S (every S-th)");
  for (size_t i = 0; i < parts.size(); ++i) {
    if (!ParseCount(parts[i], &values[i]) || values[i] < 0) {
      return bad("expected A:B (A to B inclusive) or A:B:S (every S-th), non-negative integers");
    }
  }
  TimeRange range{values[0], parts.size() == 1 ? values[0] : values[1], values[2]};
  if (range.first > range.last) return bad("the first step is after the last");
  if (range.last > kMaxTimestep) return bad("time steps go up to " + std::to_string(kMaxTimestep));
  if (range.stride < 1) return bad("the stride must be 1 or more");
  return range;
}

Result<std::vector<SeriesStep>> ExpandTimeSeries(const SourceSpec& spec, const TimeRange& range) {
  std::vector<SeriesStep> steps;
  if (!HasConversion(spec.path)) {  // one 4-D file: its volumes
    for (int64_t t : range.Steps()) {
      steps.push_back({t, spec});
      steps.back().spec.volume = t;
    }
    return steps;
  }
  VOXSTORE_ASSIGN_OR_RETURN(NumberPattern pattern,
                            ParseNumberPattern(spec.path, "--input", "run/step_%04d.nhdr"));
  for (int64_t t : range.Steps()) {
    steps.push_back({t, spec});
    steps.back().spec.path = pattern.Format(t);
  }
  return steps;
}

}  // namespace voxstore
