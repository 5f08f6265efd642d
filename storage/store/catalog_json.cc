#include "storage/store/catalog_json.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "storage/metacell/metacell_grid.h"

namespace voxstore {
namespace {

using Json = nlohmann::ordered_json;

constexpr char kFormatName[] = "voxstore";

// Reads typed fields of catalog.json, naming `path` and the field in every error.
class FieldReader {
 public:
  explicit FieldReader(const std::string& path) : path_(path) {}

  Status Error(const std::string& field, const std::string& what) const {
    return Status::Corruption(path_ + ": field '" + field + "' " + what);
  }
  Result<const Json*> Get(const Json& obj, const std::string& key, const std::string& field) const {
    auto it = obj.find(key);
    if (it == obj.end()) return Status::Corruption(path_ + ": missing field '" + field + "'");
    return &*it;
  }
  Result<uint64_t> Uint(const Json& obj, const std::string& key, const std::string& prefix = "") const {
    VOXSTORE_ASSIGN_OR_RETURN(const Json* v, Get(obj, key, prefix + key));
    if (!v->is_number_unsigned()) return Error(prefix + key, "must be a non-negative integer");
    return v->get<uint64_t>();
  }
  Result<std::string> String(const Json& obj, const std::string& key, const std::string& prefix = "") const {
    VOXSTORE_ASSIGN_OR_RETURN(const Json* v, Get(obj, key, prefix + key));
    if (!v->is_string()) return Error(prefix + key, "must be a string");
    return v->get<std::string>();
  }
  // An array of exactly N finite numbers.
  template <size_t N>
  Result<std::array<double, N>> Numbers(const Json& obj, const std::string& key, const std::string& prefix = "") const {
    VOXSTORE_ASSIGN_OR_RETURN(const Json* v, Get(obj, key, prefix + key));
    const bool ok = v->is_array() && v->size() == N && std::all_of(v->begin(), v->end(), [](const Json& e) {
      return e.is_number() && std::isfinite(e.get<double>());
    });
    if (!ok) return Error(prefix + key, "must be an array of " + std::to_string(N) + " finite numbers");
    std::array<double, N> numbers;
    for (size_t i = 0; i < N; ++i) numbers[i] = (*v)[i].get<double>();
    return numbers;
  }

 private:
  const std::string& path_;
};

Result<StoreDescription> ParseDescription(const Json& j, const FieldReader& r) {
  StoreDescription d;
  VOXSTORE_ASSIGN_OR_RETURN(const Json* dims, r.Get(j, "dims", "dims"));
  const bool dims_ok = dims->is_array() && dims->size() == 3 &&
                       std::all_of(dims->begin(), dims->end(), [](const Json& e) { return e.is_number_unsigned(); });
  if (!dims_ok) return r.Error("dims", "must be an array of 3 non-negative integers");
  d.volume.dims = {(*dims)[0].get<int64_t>(), (*dims)[1].get<int64_t>(), (*dims)[2].get<int64_t>()};
  if (!ValidateDims(d.volume.dims, "dims").ok()) return r.Error("dims", "must hold 3 dimensions >= 2");

  VOXSTORE_ASSIGN_OR_RETURN(std::string type, r.String(j, "type"));
  const auto scalar = ParseScalarType(type);
  if (!scalar) return r.Error("type", "must be one of uint8, uint16, int16, float32 (got '" + type + "')");
  d.volume.type = *scalar;

  VOXSTORE_ASSIGN_OR_RETURN(d.volume.spacing, r.Numbers<3>(j, "spacing"));
  for (double s : d.volume.spacing) {
    if (!(std::isfinite(s) && s > 0)) return r.Error("spacing", "must hold 3 positive numbers");
  }
  VOXSTORE_ASSIGN_OR_RETURN(uint64_t m, r.Uint(j, "metacell_size"));
  if (!IsValidMetacellSize(static_cast<int>(std::min<uint64_t>(m, 1024)))) {
    return r.Error("metacell_size", "must be 4, 8 or 16");
  }
  d.metacell_size = static_cast<int>(m);
  if (!MetacellGrid::Validate(d.volume.dims, d.metacell_size).ok()) {
    return r.Error("dims", "has more metacells than 32-bit IDs can number");
  }
  VOXSTORE_ASSIGN_OR_RETURN(uint64_t partitions, r.Uint(j, "partitions"));
  if (partitions < 1 || partitions > 1 << 20) return r.Error("partitions", "must be between 1 and 1048576");
  d.partitions = static_cast<int>(partitions);
  VOXSTORE_ASSIGN_OR_RETURN(std::string compression, r.String(j, "compression"));
  const auto c = ParseCompression(compression);
  if (!c) return r.Error("compression", "must be none or zstd (got '" + compression + "')");
  d.compression = *c;
  // Source metadata (optional: a store of a raw volume has none).
  if (auto world = j.find("world"); world != j.end()) {
    if (!world->is_object()) return r.Error("world", "must be an object");
    WorldFrame frame;
    VOXSTORE_ASSIGN_OR_RETURN(frame.voxel_to_world, r.Numbers<12>(*world, "voxel_to_world", "world."));
    VOXSTORE_ASSIGN_OR_RETURN(frame.space, r.String(*world, "space", "world."));
    d.volume.world = std::move(frame);
  }
  if (auto rescale = j.find("rescale"); rescale != j.end()) {
    VOXSTORE_ASSIGN_OR_RETURN(const auto pair, r.Numbers<2>(j, "rescale"));
    d.volume.rescale = ValueRescale{pair[0], pair[1]};
  }
  return d;
}

Result<TimeStepEntry> ParseEntry(const Json& j, const std::string& prefix, const FieldReader& r) {
  if (!j.is_object()) return r.Error(prefix.substr(0, prefix.size() - 1), "must be an object");
  TimeStepEntry e;
  VOXSTORE_ASSIGN_OR_RETURN(uint64_t t, r.Uint(j, "timestep", prefix));
  if (t > static_cast<uint64_t>(kMaxTimestep)) {
    return r.Error(prefix + "timestep", "must be at most " + std::to_string(kMaxTimestep));
  }
  e.timestep = static_cast<int64_t>(t);
  VOXSTORE_ASSIGN_OR_RETURN(e.directory, r.String(j, "directory", prefix));
  int64_t dir_step = 0;
  uint64_t generation = 0;
  if (!ParseStepDirectoryName(e.directory, &dir_step, &generation) || dir_step != e.timestep) {
    return r.Error(prefix + "directory", "must be a step directory name of time step " + std::to_string(t) +
                                             " (got '" + e.directory + "')");
  }
  TimeStepStats& s = e.stats;
  std::pair<const char*, uint64_t*> counters[] = {
      {"metacells", &s.metacells},     {"distinct_intervals", &s.distinct_intervals},
      {"distinct_endpoints", &s.distinct_endpoints}, {"index_bytes", &s.index_bytes},
      {"standard_index_bytes", &s.standard_index_bytes}, {"data_bytes", &s.data_bytes},
      {"raw_bytes", &s.raw_bytes},     {"record_bytes", &s.record_bytes}};
  for (auto& [key, out] : counters) {
    VOXSTORE_ASSIGN_OR_RETURN(*out, r.Uint(j, key, prefix));
  }
  if (auto it = j.find("stats"); it != j.end()) {
    if (!it->is_object()) return r.Error(prefix + "stats", "must be an object");
    for (const auto& [key, value] : it->items()) {
      if (!value.is_number()) return r.Error(prefix + "stats." + key, "must be a number");
      s.extra[key] = value.get<double>();
    }
  }
  return e;
}

}  // namespace

std::string CatalogToJson(const CatalogContents& contents) {
  const StoreDescription& d = contents.description;
  Json j;
  j["format"] = kFormatName;
  j["format_version"] = kStoreFormatVersion;
  j["dims"] = {d.volume.dims.x, d.volume.dims.y, d.volume.dims.z};
  j["type"] = std::string(ScalarTypeName(d.volume.type));
  j["spacing"] = {d.volume.spacing[0], d.volume.spacing[1], d.volume.spacing[2]};
  if (d.volume.world) j["world"] = {{"voxel_to_world", d.volume.world->voxel_to_world}, {"space", d.volume.world->space}};
  if (d.volume.rescale) j["rescale"] = {d.volume.rescale->slope, d.volume.rescale->intercept};
  j["metacell_size"] = d.metacell_size;
  j["partitions"] = d.partitions;
  j["compression"] = std::string(CompressionName(d.compression));
  j["timesteps"] = Json::array();
  for (const TimeStepEntry& e : contents.steps) {
    const TimeStepStats& s = e.stats;
    Json step;
    step["timestep"] = e.timestep;
    step["directory"] = e.directory;
    step["metacells"] = s.metacells;
    step["distinct_intervals"] = s.distinct_intervals;
    step["distinct_endpoints"] = s.distinct_endpoints;
    step["index_bytes"] = s.index_bytes;
    step["standard_index_bytes"] = s.standard_index_bytes;
    step["data_bytes"] = s.data_bytes;
    step["raw_bytes"] = s.raw_bytes;
    step["record_bytes"] = s.record_bytes;
    step["stats"] = Json::object();
    for (const auto& [key, value] : s.extra) step["stats"][key] = value;
    j["timesteps"].push_back(std::move(step));
  }
  return j.dump(2) + "\n";
}

Result<CatalogContents> CatalogFromJson(const std::string& text, const std::string& path) {
  Json j;
  try {
    j = Json::parse(text);
  } catch (const Json::parse_error& e) {
    return Status::Corruption(path + ": malformed JSON at byte " + std::to_string(e.byte));
  } catch (const Json::out_of_range&) {  // a number beyond double's range (found by the catalog fuzzer)
    return Status::Corruption(path + ": malformed JSON (a number out of range)");
  }
  if (!j.is_object()) return Status::Corruption(path + ": malformed catalog (expected a JSON object)");
  FieldReader r(path);
  VOXSTORE_ASSIGN_OR_RETURN(std::string format, r.String(j, "format"));
  if (format != kFormatName) return r.Error("format", "must be \"voxstore\" (got '" + format + "')");
  VOXSTORE_ASSIGN_OR_RETURN(uint64_t version, r.Uint(j, "format_version"));
  if (version != kStoreFormatVersion) {
    return Status::Unsupported(path + ": format_version " + std::to_string(version) + " is not supported (expected " +
                               std::to_string(kStoreFormatVersion) + ")");
  }
  CatalogContents contents;
  VOXSTORE_ASSIGN_OR_RETURN(contents.description, ParseDescription(j, r));
  VOXSTORE_ASSIGN_OR_RETURN(const Json* steps, r.Get(j, "timesteps", "timesteps"));
  if (!steps->is_array()) return r.Error("timesteps", "must be an array");
  for (size_t i = 0; i < steps->size(); ++i) {
    VOXSTORE_ASSIGN_OR_RETURN(TimeStepEntry e, ParseEntry((*steps)[i], "timesteps[" + std::to_string(i) + "].", r));
    contents.steps.push_back(std::move(e));
  }
  std::sort(contents.steps.begin(), contents.steps.end(),
            [](const TimeStepEntry& a, const TimeStepEntry& b) { return a.timestep < b.timestep; });
  for (size_t i = 1; i < contents.steps.size(); ++i) {
    if (contents.steps[i].timestep == contents.steps[i - 1].timestep) {
      return r.Error("timesteps", "lists time step " + std::to_string(contents.steps[i].timestep) + " twice");
    }
  }
  return contents;
}

}  // namespace voxstore
