// voxstore query: isosurfaces of (time step, λ) pairs from a store, as PLY meshes or counts,
// with the statistics of DESIGN.md (--stats, --json). Sweeps over λ and t run in one process
// (dissertation Tables 4.4 and 4.5).
#include <nlohmann/json.hpp>
#include <ostream>

#include "index/step/time_step_reader.h"
#include "query/isosurface_query.h"
#include "query/ply_writer.h"
#include "tools/cli_values.h"
#include "tools/command.h"
#include "tools/format.h"

namespace voxstore::tools {

namespace po = boost::program_options;

namespace {

Result<FileOptions> ParseIoMode(const std::string& mode) {
  if (mode == "direct") return FileOptions{.direct_io = true};
  if (mode == "mmap") return FileOptions{.use_mmap = true};
  if (mode == "buffered") return FileOptions{};
  return Status::InvalidArgument("--io '" + mode + "': expected direct, mmap or buffered");
}

// "mesh.ply" → "mesh_t3_iso128.ply" when a run writes several meshes.
std::string MeshPath(const std::string& out, bool several, int64_t t, double iso) {
  if (!several || out == "-") return out;
  char suffix[64];
  std::snprintf(suffix, sizeof suffix, "_t%lld_iso%g", static_cast<long long>(t), iso);
  const size_t dot = out.rfind(".ply");
  return dot == std::string::npos ? out + suffix : out.substr(0, dot) + suffix + out.substr(dot);
}

nlohmann::json StatsJson(int64_t t, double iso, const query::QueryStats& s) {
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
          {"seconds",
           {{"retrieval", s.retrieval_seconds},
            {"triangulation", s.triangulation_seconds},
            {"output", s.output_seconds},
            {"total", s.total_seconds}}}};
}

void PrintStats(std::ostream& os, int64_t t, double iso, const query::QueryStats& s) {
  os << "t=" << t << " iso=" << iso << ": " << s.active_metacells << " active metacells, " << s.triangles
     << " triangles, " << s.vertices << " vertices; read " << FormatBytes(s.bytes_read) << " in " << s.requests
     << " requests (" << FormatFixed(s.active_bytes ? static_cast<double>(s.bytes_read) / s.active_bytes : 1.0, 3)
     << "x the active records), retrieval " << FormatSeconds(s.retrieval_seconds) << " ("
     << FormatFixed(s.retrieval_seconds > 0 ? s.bytes_read / 1e6 / s.retrieval_seconds : 0, 0)
     << " MB/s), triangulation " << FormatSeconds(s.triangulation_seconds) << ", output "
     << FormatSeconds(s.output_seconds) << ", total " << FormatSeconds(s.total_seconds) << " ("
     << FormatFixed(s.total_seconds > 0 ? s.triangles / 1e6 / s.total_seconds : 0, 2) << " M triangles/s)\n";
}

}  // namespace

int RunQuery(const std::vector<std::string>& args, CommandContext& ctx) {
  po::options_description options("query options");
  std::string store, timesteps, isos, out, io, budget;
  bool count_only = false, stats_flag = false, json = false, drop_cache = false;
  query::QueryOptions query_options;
  options.add_options()
      ("store", po::value(&store)->required(), "store directory")
      ("timestep", po::value(&timesteps)->default_value("0"), "time step T or range A:B")
      ("iso", po::value(&isos)->required(), "isovalue λ, list a,b,c or sweep A:B:STEP")
      ("out", po::value(&out), "PLY mesh to write ('-' for stdout); several queries add _t<T>_iso<λ>")
      ("count-only", po::bool_switch(&count_only), "count triangles, write nothing (the default without --out)")
      ("normals", po::bool_switch(&query_options.normals), "write per-vertex normals from the gradient")
      ("io", po::value(&io)->default_value("direct"), "brick reads: direct, mmap or buffered")
      ("drop-cache", po::bool_switch(&drop_cache), "drop the brick file's cached pages before each query (cold cache)")
      ("threads", po::value(&query_options.threads)->default_value(0), "triangulation threads (0 = all cores)")
      ("memory-budget", po::value(&budget)->default_value("1G"), "memory for records in flight")
      ("stats", po::bool_switch(&stats_flag), "print per-query statistics")
      ("json", po::bool_switch(&json), "print one JSON object per query");
  po::variables_map vm;
  bool help = false;
  if (!ParseCommandLine("query", options, args, ctx, &vm, &help)) return 2;
  if (help) return 0;

  auto steps = ParseIntRange("timestep", timesteps);
  if (!steps.ok()) return ReportError("query", steps.status(), ctx);
  auto values = ParseValueSweep("iso", isos);
  if (!values.ok()) return ReportError("query", values.status(), ctx);
  auto file_options = ParseIoMode(io);
  if (!file_options.ok()) return ReportError("query", file_options.status(), ctx);
  auto bytes = ParseByteSize("memory-budget", budget);
  if (!bytes.ok()) return ReportError("query", bytes.status(), ctx);
  // Half the budget for records in flight; the rest for the mesh merger and output buffers.
  query_options.batch_bytes = std::min<size_t>(query_options.batch_bytes, *bytes / 2 / (query_options.queue_batches + 1));
  if (out.empty()) count_only = true;

  auto catalog = Catalog::Open(ctx.fs, store);
  if (!catalog.ok()) return ReportError("query", catalog.status(), ctx);
  const ScalarType type = catalog->description().volume.type;
  for (double iso : *values) {
    if (Status s = query::ValidateIsovalue(iso, type); !s.ok()) return ReportError("query", s, ctx);
  }
  const bool several = steps->size() * values->size() > 1;
  if (out == "-" && several) {
    return ReportError("query", Status::InvalidArgument("--out -: only one mesh can go to stdout"), ctx);
  }
  std::ostream& report = out == "-" ? ctx.err : ctx.out;  // keep stdout clean for the mesh
  for (int64_t t : *steps) {
    auto step = index::OpenTimeStep(ctx.fs, *catalog, t, *file_options);
    if (!step.ok()) return ReportError("query", step.status(), ctx);
    for (double iso : *values) {
      std::unique_ptr<query::MeshSink> sink;
      if (count_only) {
        sink = std::make_unique<query::CountingMeshSink>();
      } else {
        auto writer = out == "-" ? query::PlyWriter::ToStream(ctx.fs, store, &ctx.out, query_options.normals)
                                 : query::PlyWriter::ToFile(ctx.fs, MeshPath(out, several, t, iso), query_options.normals);
        if (!writer.ok()) return ReportError("query", writer.status(), ctx);
        sink = std::move(*writer);
      }
      if (drop_cache) step->bricks->DropCache();
      query::QueryStats stats;
      Status s = query::RunIsosurfaceQuery(*step, iso, query_options, sink.get(), &stats);
      if (!s.ok()) return ReportError("query", s, ctx);
      if (json) {
        report << StatsJson(t, iso, stats).dump() << "\n";
      } else if (stats_flag) {
        PrintStats(report, t, iso, stats);
      } else {
        report << "t=" << t << " iso=" << iso << ": " << stats.triangles << " triangles, " << stats.vertices
               << " vertices" << (count_only ? "" : " -> " + MeshPath(out, several, t, iso)) << "\n";
      }
    }
  }
  return 0;
}

}  // namespace voxstore::tools
