#include "index/partition/partition_layout.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <random>

namespace voxstore::index {
namespace {

constexpr char kLayoutFormat[] = "voxstore-partitions";
constexpr uint64_t kLayoutVersion = 1;
constexpr uint64_t kTokenLimit = uint64_t{1} << 53;

}  // namespace

std::string PartitionLayout::PartitionPath(int r) const {
  const std::string& d = dirs[static_cast<size_t>(r)];
  return !d.empty() && d[0] == '/' ? d : JoinPath(store_dir, d);
}

std::string DefaultPartitionDirName(int rank) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "part-%03d", rank);
  return buf;
}

Status WritePartitionLayout(FileSystem* fs, const PartitionLayout& layout) {
  nlohmann::ordered_json j;
  j["format"] = kLayoutFormat;
  j["format_version"] = kLayoutVersion;
  j["partitions"] = layout.dirs;
  return WriteFileAtomically(fs, JoinPath(layout.store_dir, kPartitionLayoutFileName), j.dump(2) + "\n");
}

Result<PartitionLayout> ReadPartitionLayout(FileSystem* fs, const std::string& store_dir) {
  const std::string path = JoinPath(store_dir, kPartitionLayoutFileName);
  if (!fs->FileExists(path)) {
    return Status::NotFound(store_dir + ": partitioned store without " + std::string(kPartitionLayoutFileName));
  }
  VOXSTORE_ASSIGN_OR_RETURN(std::string text, ReadFileToString(fs, path));
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    return Status::Corruption(path + ": malformed JSON at byte " + std::to_string(e.byte));
  } catch (const nlohmann::json::out_of_range&) {  // a number beyond double's range
    return Status::Corruption(path + ": malformed JSON (a number out of range)");
  }
  auto bad = [&](const std::string& what) { return Status::Corruption(path + ": " + what); };
  // Compared as JSON: value("format", "") would throw on a format that is not a string.
  if (!j.is_object() || j["format"] != kLayoutFormat) return bad("field 'format' must be \"voxstore-partitions\"");
  if (!j.contains("format_version") || j["format_version"] != kLayoutVersion) {
    return bad("field 'format_version' must be " + std::to_string(kLayoutVersion));
  }
  const auto it = j.find("partitions");
  if (it == j.end() || !it->is_array() || it->empty()) return bad("field 'partitions' must be a non-empty array");
  PartitionLayout layout{store_dir, {}};
  for (const auto& d : *it) {
    if (!d.is_string() || d.get<std::string>().empty()) return bad("field 'partitions' must hold directory names");
    layout.dirs.push_back(d.get<std::string>());
  }
  return layout;
}

std::optional<uint64_t> IngestToken(const TimeStepEntry& entry) {
  const auto it = entry.stats.extra.find(kIngestTokenKey);
  if (it == entry.stats.extra.end() || !(it->second >= 0) || it->second >= static_cast<double>(kTokenLimit) ||
      std::floor(it->second) != it->second) {
    return std::nullopt;
  }
  return static_cast<uint64_t>(it->second);
}

uint64_t NewIngestToken() {
  std::random_device device;
  std::mt19937_64 rng((static_cast<uint64_t>(device()) << 32) ^ device());
  return rng() % kTokenLimit;
}

}  // namespace voxstore::index
