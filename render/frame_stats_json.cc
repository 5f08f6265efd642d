// FrameStatsToJson (voxstore/render.h): the keys `voxstore render --json` prints.
#include <nlohmann/json.hpp>

#include "voxstore/render.h"

namespace voxstore {

std::string FrameStatsToJson(const FrameStats& s) {
  const bool dvr = s.mode == "dvr";
  nlohmann::json per_thread = nlohmann::json::array();
  for (const FrameThreadStats& w : s.per_thread) {
    nlohmann::json t = {{"rays", w.rays},
                        {"traversal_steps", w.traversal_steps},
                        {"phase1_nodes", w.phase1_nodes},
                        {"phase1_seconds", w.phase1_seconds},
                        {"phase2_seconds", w.phase2_seconds}};
    if (dvr) {
      t["composition_steps"] = w.composition_steps;
    } else {
      t["intersections"] = w.intersections;
    }
    per_thread.push_back(std::move(t));
  }
  nlohmann::json cache = {{"hits", s.cache.hits},           {"misses", s.cache.misses},
                          {"prefetched", s.cache.prefetched}, {"evictions", s.cache.evictions},
                          {"bytes_read", s.cache.bytes_read}, {"resident_bytes", s.cache.resident_bytes},
                          {"peak_bytes", s.cache.peak_bytes}};
  if (s.cache.file_bytes_read) cache["file_bytes_read"] = *s.cache.file_bytes_read;
  nlohmann::json j = {{"mode", s.mode},
                      {"width", s.width},
                      {"height", s.height},
                      {"k", s.k},
                      {"block_size", s.block_size},
                      {"threads", s.threads},
                      {"seconds", {{"phase1", s.phase1_seconds}, {"phase2", s.phase2_seconds}, {"total", s.total_seconds}}},
                      {"rays", s.rays},
                      {"rays_without_hit", s.rays_without_hit},
                      {"resumed_rays", s.resumed_rays},
                      {"traversal_steps", s.traversal_steps},
                      {"lists_full", s.lists_full},
                      {"tile_groups", s.tile_groups},
                      {"bono_bytes", s.bono_bytes},
                      {"spatial_index", s.stored_spatial_index ? "stored" : "built"},
                      {"cache", cache},
                      {"per_thread", per_thread}};
  if (dvr) {
    j.update({{"early_terminated", s.early_terminated},
              {"composition_steps", s.composition_steps},
              {"composition_steps_beyond_k", s.composition_steps_beyond_k},
              {"esl_efficiency", s.esl_efficiency}});
  } else {
    j.update({{"intersections", s.intersections}, {"composition_steps", 0}});
  }
  return j.dump();
}

}  // namespace voxstore
