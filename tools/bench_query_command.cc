// voxstore bench query: indexed queries (compact interval tree, brick reads from the page cache)
// against a full marching-cubes scan of every stored metacell held in memory, for an isovalue
// sweep, in one process. The scan classifies every cell of every non-constant metacell — less
// work than a scan of the whole volume, so the baseline is a conservative one. Both must produce
// the same triangle and vertex counts ("faster but different" is an error).
#include <chrono>
#include <ostream>

#include "index/step/time_step_reader.h"
#include "query/isosurface.h"
#include "query/isosurface_query.h"
#include "tools/bench_command.h"
#include "tools/cli_values.h"
#include "tools/format.h"

namespace voxstore::tools {
namespace {

namespace po = boost::program_options;

Result<std::vector<char>> LoadAllRecords(const index::TimeStep& step) {
  std::vector<char> records;
  records.reserve(step.bricks->record_count() * step.bricks->record_bytes());
  VOXSTORE_RETURN_IF_ERROR(step.bricks->ReadRecords(0, step.bricks->record_count(), [&](const char* r, size_t n) {
    records.insert(records.end(), r, r + n * step.bricks->record_bytes());
    return Status::Ok();
  }));
  return records;
}

}  // namespace

int RunBenchQuery(const std::vector<std::string>& args, CommandContext& ctx) {
  po::options_description options("bench query options");
  std::string store, isos;
  int64_t timestep = 0;
  int repeats = 3, threads = 0;
  bool json = false;
  options.add_options()
      ("store", po::value(&store)->required(), "store directory")
      ("timestep", po::value(&timestep)->default_value(0), "time step")
      ("iso", po::value(&isos)->required(), "isovalues: a list a,b,c or a sweep A:B:STEP")
      ("repeats", po::value(&repeats)->default_value(3), "runs of each measurement (the median is reported)")
      ("threads", po::value(&threads)->default_value(0), "threads for both (0 = all cores)")
      ("json", po::bool_switch(&json), "print JSON pairs");
  po::variables_map vm;
  bool help = false;
  if (!ParseCommandLine("bench query", options, args, ctx, &vm, &help)) return 2;
  if (help) return 0;
  auto sweep = ParseValueSweep("iso", isos);
  if (!sweep.ok()) return ReportError("bench query", sweep.status(), ctx);
  auto catalog = Catalog::Open(ctx.fs, store);
  if (!catalog.ok()) return ReportError("bench query", catalog.status(), ctx);
  auto step = index::OpenTimeStep(ctx.fs, *catalog, timestep, FileOptions{.use_mmap = true});
  if (!step.ok()) return ReportError("bench query", step.status(), ctx);
  auto all = LoadAllRecords(*step);  // also warms the page cache for the indexed queries
  if (!all.ok()) return ReportError("bench query", all.status(), ctx);
  const size_t rb = step->bricks->record_bytes();
  const size_t total = all->size() / rb;

  for (double iso : *sweep) {
    std::vector<double> scan_s, query_s;
    uint64_t scan_triangles = 0, scan_vertices = 0;
    QueryStats q;
    for (int r = 0; r < repeats; ++r) {
      CountingMeshSink scan_sink;
      query::IsosurfaceStats scan;
      query::IsosurfaceOptions io;
      io.threads = threads;
      Status s = VisitScalarType(step->type, [&]<typename T>() {
        return query::ExtractIsosurface<T>(all->data(), total, step->grid, iso, io, &scan_sink, &scan);
      });
      if (!s.ok()) return ReportError("bench query", s, ctx);
      scan_s.push_back(scan.seconds);
      scan_triangles = scan.triangles;
      scan_vertices = scan.vertices;
      CountingMeshSink query_sink;
      QueryOptions qo;
      qo.threads = threads;
      s = query::RunIsosurfaceQuery(*step, iso, qo, &query_sink, &q);
      if (!s.ok()) return ReportError("bench query", s, ctx);
      query_s.push_back(q.total_seconds);
    }
    if (q.triangles != scan_triangles || q.vertices != scan_vertices) {
      return ReportError("bench query", Status::Corruption("iso " + std::to_string(iso) + ": query gave " +
                                                            std::to_string(q.triangles) + " triangles, the scan " +
                                                            std::to_string(scan_triangles)), ctx);
    }
    const double active = total ? 100.0 * q.active_metacells / total : 0;
    if (!json) {
      ctx.out << "iso " << iso << ": " << q.active_metacells << " of " << total << " metacells active ("
              << FormatFixed(active, 1) << "%), " << q.triangles << " triangles\n";
    }
    PrintBenchPair({"query seconds iso=" + FormatFixed(iso, 3) + " active=" + FormatFixed(active, 1) + "%",
                    Median(scan_s), Median(query_s), "s", /*higher_is_better=*/false},
                   json, ctx);
  }
  return 0;
}

}  // namespace voxstore::tools
