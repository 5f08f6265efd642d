#include "tools/info_json.h"

#include <cmath>

namespace voxstore::tools {

nlohmann::json StepJson(const TimeStepEntry& e) {
  const TimeStepStats& s = e.stats;
  nlohmann::json j = {{"timestep", e.timestep},
                      {"directory", e.directory},
                      {"metacells", s.metacells},
                      {"distinct_intervals", s.distinct_intervals},
                      {"distinct_endpoints", s.distinct_endpoints},
                      {"index_bytes", s.index_bytes},
                      {"standard_index_bytes", s.standard_index_bytes},
                      {"data_bytes", s.data_bytes},
                      {"raw_bytes", s.raw_bytes},
                      {"record_bytes", s.record_bytes},
                      {"compression_ratio", s.data_bytes ? static_cast<double>(s.raw_bytes) / s.data_bytes : 1.0}};
  for (const auto& [k, v] : s.extra) {
    // Counts and ingest tokens are integers: print them as such.
    if (std::floor(v) == v && std::fabs(v) < 9007199254740992.0) {
      j[k] = static_cast<int64_t>(v);
    } else {
      j[k] = v;
    }
  }
  return j;
}

nlohmann::json StoreInfoJson(const StoreInfo& info) {
  const StoreDescription& d = info.description;
  nlohmann::json j = {{"dims", {d.volume.dims.x, d.volume.dims.y, d.volume.dims.z}},
                      {"type", ScalarTypeName(d.volume.type)},
                      {"spacing", d.volume.spacing},
                      {"metacell_size", d.metacell_size},
                      {"partitions", d.partitions},
                      {"compression", CompressionName(d.compression)},
                      {"catalog_bytes", info.catalog_bytes},
                      {"all_index_bytes", info.index_bytes},
                      {"store_bytes", info.store_bytes},
                      {"timesteps", nlohmann::json::array()}};
  if (d.volume.world) {
    j["world"] = {{"voxel_to_world", d.volume.world->voxel_to_world}, {"space", d.volume.world->space}};
  }
  if (d.volume.rescale) j["rescale"] = {{"slope", d.volume.rescale->slope}, {"intercept", d.volume.rescale->intercept}};
  if (info.partition_paths.size() > 1) j["partition_dirs"] = info.partition_paths;
  return j;
}

nlohmann::json StepInfoJson(const StepInfo& step, bool partitioned) {
  nlohmann::json j = StepJson(step.entry);
  j["files"] = step.file_bytes;
  j["step_bytes"] = step.bytes;
  if (partitioned) j["partition_metacells"] = step.partition_metacells;
  return j;
}

nlohmann::json HistogramJson(const StepHistogram& h) {
  return nlohmann::json{{"min", h.min},         {"max", h.max},
                        {"bin_lo", h.bin_lo},   {"bin_width", h.bin_width},
                        {"bins", h.counts.size()}, {"counts", h.counts}};
}

}  // namespace voxstore::tools
