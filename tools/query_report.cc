#include "tools/query_report.h"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "tools/format.h"

namespace voxstore::tools {
namespace {

// The slowest rank's image seconds, per phase.
ImageSeconds Slowest(const std::vector<ImageSeconds>& ranks) {
  ImageSeconds slowest;
  for (const ImageSeconds& r : ranks) {
    slowest.rasterization = std::max(slowest.rasterization, r.rasterization);
    slowest.compositing = std::max(slowest.compositing, r.compositing);
  }
  return slowest;
}

nlohmann::json SecondsJson(const QueryStats& s, const ImageSeconds* image) {
  nlohmann::json j = {{"retrieval", s.retrieval_seconds},
                      {"triangulation", s.triangulation_seconds},
                      {"output", s.output_seconds},
                      {"total", s.total_seconds}};
  if (image) {
    j["rasterization"] = image->rasterization;
    j["compositing"] = image->compositing;
  }
  return j;
}

nlohmann::json StatsJson(int64_t t, double iso, const QueryStats& s, const ImageSeconds* image) {
  return {{"timestep", t},
          {"iso", iso},
          {"active_metacells", s.active_metacells},
          {"active_cells", s.active_cells},
          {"triangles", s.triangles},
          {"vertices", s.vertices},
          {"bytes_read", s.bytes_read},
          {"active_bytes", s.active_bytes},
          {"requests", s.requests},
          {"ranges", s.ranges},
          {"triangles_per_second", s.total_seconds > 0 ? s.triangles / s.total_seconds : 0.0},
          {"read_mb_per_second", s.retrieval_seconds > 0 ? s.bytes_read / 1e6 / s.retrieval_seconds : 0.0},
          {"seconds", SecondsJson(s, image)}};
}

// The DESIGN.md line of a distributed query: the totals plus "ranks" and "balance".
nlohmann::json DistributedJson(const QueryFigures& f) {
  const query::DistributedQueryResult& r = f.result;
  const ImageSeconds slowest = Slowest(f.image);
  nlohmann::json j = StatsJson(f.timestep, f.iso, r.total, f.image.empty() ? nullptr : &slowest);
  j["ranks"] = nlohmann::json::array();
  for (size_t k = 0; k < r.ranks.size(); ++k) {
    const QueryStats& s = r.ranks[k];
    j["ranks"].push_back({{"rank", k},
                          {"active_metacells", s.active_metacells},
                          {"triangles", s.triangles},
                          {"vertices", s.vertices},
                          {"bytes_read", s.bytes_read},
                          {"seconds", SecondsJson(s, k < f.image.size() ? &f.image[k] : nullptr)}});
  }
  j["balance"] = {{"max_minus_min", r.balance.max_minus_min()},
                  {"bound", r.balance.bound},
                  {"metacells", r.balance.metacells},
                  {"max_active", r.balance.max_active},
                  {"min_active", r.balance.min_active}};
  return j;
}

// ", rasterization 3.1 ms, compositing 8.0 ms" when there is an image.
std::string ImageText(const ImageSeconds* image) {
  if (!image) return "";
  return ", rasterization " + FormatSeconds(image->rasterization) + ", compositing " +
         FormatSeconds(image->compositing);
}

void PrintStats(std::ostream& os, int64_t t, double iso, const QueryStats& s, const ImageSeconds* image) {
  os << "t=" << t << " iso=" << iso << ": " << s.active_metacells << " active metacells, " << s.triangles
     << " triangles, " << s.vertices << " vertices; read " << FormatBytes(s.bytes_read) << " in " << s.requests
     << " requests (" << FormatFixed(s.active_bytes ? static_cast<double>(s.bytes_read) / s.active_bytes : 1.0, 3)
     << "x the active records), retrieval " << FormatSeconds(s.retrieval_seconds) << " ("
     << FormatFixed(s.retrieval_seconds > 0 ? s.bytes_read / 1e6 / s.retrieval_seconds : 0, 0)
     << " MB/s), triangulation " << FormatSeconds(s.triangulation_seconds) << ", output "
     << FormatSeconds(s.output_seconds) << ", total " << FormatSeconds(s.total_seconds) << " ("
     << FormatFixed(s.total_seconds > 0 ? s.triangles / 1e6 / s.total_seconds : 0, 2) << " M triangles/s)"
     << ImageText(image) << "\n";
}

}  // namespace

std::string QueryFiguresJson(const QueryFigures& f, bool distributed) {
  if (distributed) return DistributedJson(f).dump();
  return StatsJson(f.timestep, f.iso, f.result.local, f.image.empty() ? nullptr : &f.image[0]).dump();
}

void PrintQueryFigures(std::ostream& os, const QueryFigures& f, bool distributed) {
  if (!distributed) {
    PrintStats(os, f.timestep, f.iso, f.result.local, f.image.empty() ? nullptr : &f.image[0]);
    return;
  }
  const query::DistributedQueryResult& r = f.result;
  const ImageSeconds slowest = Slowest(f.image);
  PrintStats(os, f.timestep, f.iso, r.total, f.image.empty() ? nullptr : &slowest);
  for (size_t k = 0; k < r.ranks.size(); ++k) {
    const QueryStats& s = r.ranks[k];
    os << "  rank " << k << ": " << s.active_metacells << " active metacells, " << s.triangles << " triangles, "
       << "retrieval " << FormatSeconds(s.retrieval_seconds) << ", triangulation "
       << FormatSeconds(s.triangulation_seconds) << ", total " << FormatSeconds(s.total_seconds)
       << ImageText(k < f.image.size() ? &f.image[k] : nullptr) << "\n";
  }
  os << "  balance: max - min active metacells " << r.balance.max_minus_min() << " (bound 2*sqrt(N/p) = "
     << FormatFixed(r.balance.bound, 1) << " for N = " << r.balance.metacells << ", p = " << r.ranks.size() << ")\n";
}

}  // namespace voxstore::tools
