// voxstore query: isosurfaces of (time step, λ) pairs from a store, as meshes (PLY, STL, OBJ or
// glb by the output's extension; query/mesh_writer.h) or counts,
// with the statistics of DESIGN.md (--stats, --json). Sweeps over λ and t run in one process
// (dissertation Tables 4.4 and 4.5).
//
// A partitioned store is queried by p ranks (query/distributed_query.h), one per partition: under
// mpirun the MPI world's ranks (tools/cluster/mpi_world.h; -np must equal p, and a plain store
// takes -np 1), otherwise p threads of this process. Each rank writes its piece
// `mesh.<r>.ply`; rank 0 then writes `mesh.ply.pieces.json` listing them, or with --gather streams
// the pieces into one `mesh.ply`. RunRank() is one rank's whole run; MakeRankSink() makes the sink
// its mesh goes to.
#include <sched.h>

#include <array>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <thread>

#include "query/distributed_query.h"
#include "query/isosurface_query.h"
#include "query/mesh_writer.h"
#include "query/ply_writer.h"
#include "storage/base/parallel.h"
#include "tools/cli_values.h"
#include "tools/cluster/mpi_world.h"
#include "tools/command.h"
#include "tools/query_image.h"
#include "tools/query_report.h"

namespace voxstore::tools {

namespace po = boost::program_options;

namespace {

// Tag of the agreement on the pieces index (the query's range, 100-199; the library uses 100-114).
constexpr int kTagPiecesIndex = 190;
// How long a rank thread waits for another (in-process ranks).
constexpr std::chrono::seconds kRankTimeout{60};

struct QueryPlan {
  std::string store, out;
  const Store* opened = nullptr;  // the store named by `store`
  std::vector<int64_t> steps;
  std::vector<double> isos;
  bool count_only = false, stats = false, json = false, drop_cache = false, gather = false;
  bool distributed = false;  // pieces per rank, rank statistics (a partitioned store or mpirun)
  FileOptions file_options;
  QueryOptions query_options;
  const QueryImage* image = nullptr;  // --image: rasterized on the way to the sink
  std::optional<std::array<double, 12>> voxel_to_world;  // --units world: meshes through it
  bool several() const { return steps.size() * isos.size() > 1; }
};

Result<FileOptions> ParseIoMode(const std::string& mode) {
  if (mode == "direct") return FileOptions{.direct_io = true};
  if (mode == "mmap") return FileOptions{.use_mmap = true};
  if (mode == "buffered") return FileOptions{};
  return Status::InvalidArgument("--io '" + mode + "': expected direct, mmap or buffered");
}

// "mesh.ply" → "mesh_t3_iso128.ply" (any extension: it picks the mesh format) when a run writes
// several meshes.
std::string MeshPath(const std::string& out, bool several, int64_t t, double iso) {
  if (!several || out == "-") return out;
  char suffix[64];
  std::snprintf(suffix, sizeof suffix, "_t%lld_iso%g", static_cast<long long>(t), iso);
  const size_t dot = out.rfind('.'), slash = out.rfind('/');
  const bool extension = dot != std::string::npos && (slash == std::string::npos || dot > slash);
  return extension ? out.substr(0, dot) + suffix + out.substr(dot) : out + suffix;
}

// "mesh.ply" → "mesh.3.ply": rank 3's piece.
std::string PiecePath(const std::string& mesh, int rank) {
  const size_t dot = mesh.rfind(".ply");
  const size_t at = dot == std::string::npos ? mesh.size() : dot;
  return mesh.substr(0, at) + '.' + std::to_string(rank) + mesh.substr(at);
}

// Where rank `rank`'s piece of `mesh` goes: its published piece, or a temporary one under --gather.
std::string RankPiecePath(const QueryPlan& plan, const std::string& mesh, int rank) {
  if (!plan.distributed) return mesh;
  return plan.gather ? mesh + "." + std::to_string(rank) + ".piece.tmp" : PiecePath(mesh, rank);
}

std::string BaseName(const std::string& path) {
  const size_t slash = path.rfind('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

// The sink rank `rank`'s mesh of (t, λ) goes to: a counter, the mesh file, stdout, or its piece.
Result<std::unique_ptr<MeshSink>> MakeRankSink(const QueryPlan& plan, CommandContext& ctx, int rank,
                                                      const std::string& mesh) {
  if (plan.count_only) return std::unique_ptr<MeshSink>(std::make_unique<CountingMeshSink>());
  if (plan.out == "-") {
    VOXSTORE_ASSIGN_OR_RETURN(auto writer, query::PlyWriter::ToStream(ctx.fs, plan.store, &ctx.out,
                                                                      plan.query_options.normals));
    return std::unique_ptr<MeshSink>(std::move(writer));
  }
  VOXSTORE_ASSIGN_OR_RETURN(auto writer, query::OpenMeshWriter(ctx.fs, RankPiecePath(plan, mesh, rank),
                                                               plan.query_options.normals));
  return std::unique_ptr<MeshSink>(std::move(writer));
}

// Rank 0 writes `mesh.pieces.json` once every piece is complete; every rank learns the outcome.
Status WritePiecesIndex(Communicator& comm, CommandContext& ctx, const std::string& mesh,
                        int64_t t, double iso, const query::DistributedQueryResult& r) {
  Status mine;
  if (comm.rank() == 0) {
    nlohmann::json j = {{"mesh", BaseName(mesh)}, {"timestep", t}, {"iso", iso}, {"ranks", comm.size()},
                        {"triangles", r.total.triangles}, {"vertices", r.total.vertices},
                        {"pieces", nlohmann::json::array()}};
    for (size_t k = 0; k < r.ranks.size(); ++k) {
      j["pieces"].push_back({{"rank", k}, {"path", BaseName(PiecePath(mesh, static_cast<int>(k)))},
                             {"triangles", r.ranks[k].triangles}, {"vertices", r.ranks[k].vertices}});
    }
    mine = WriteFileAtomically(ctx.fs, mesh + ".pieces.json", j.dump(2) + "\n");
  }
  return AgreeOnStatus(comm, kTagPiecesIndex, mine);
}

// Gathers the ranks' temporary pieces into `mesh` on rank 0.
Status GatherMesh(const QueryPlan& plan, Communicator& comm, CommandContext& ctx, const std::string& mesh) {
  std::unique_ptr<query::PlyWriter> gathered;
  Status opened;
  if (comm.rank() == 0) {
    auto writer = query::PlyWriter::ToFile(ctx.fs, mesh, plan.query_options.normals);
    opened = writer.status();
    if (writer.ok()) gathered = std::move(*writer);
  }
  VOXSTORE_RETURN_IF_ERROR(AgreeOnStatus(comm, kTagPiecesIndex, opened));
  const Status s = query::GatherPieces(comm, ctx.fs, RankPiecePath(plan, mesh, comm.rank()), gathered.get());
  // Rank 0 may have published the mesh before a later rank failed: take it back.
  if (!s.ok() && comm.rank() == 0) (void)ctx.fs->RemoveFile(mesh);
  return s;
}

// One (t, λ) on this rank: its mesh into its sink (and its image), then the pieces index or the
// gather. Rank 0's `figures` get every rank's statistics.
Status RunOneQuery(const QueryPlan& plan, Communicator& comm, CommandContext& ctx, const index::TimeStep& step,
                   QueryFigures* figures) {
  const std::string mesh = MeshPath(plan.out, plan.several(), figures->timestep, figures->iso);
  auto sink = MakeRankSink(plan, ctx, comm.rank(), mesh);
  VOXSTORE_RETURN_IF_ERROR(AgreeOnStatus(comm, kTagPiecesIndex, sink.status()));
  std::unique_ptr<MeshSink> world;  // --units world, inside the image's sink: the image stays in voxel space
  if (plan.voxel_to_world && !plan.count_only) {
    auto opened = NewWorldUnitsMeshSink(sink->get(), *plan.voxel_to_world);
    if (!opened.ok()) return opened.status();
    world = std::move(*opened);
  }
  MeshSink* mesh_sink = world ? world.get() : sink->get();
  std::unique_ptr<RasterizingMeshSink> raster = plan.image ? plan.image->MakeSink(mesh_sink) : nullptr;
  if (plan.drop_cache) step.bricks->DropCache();
  const std::string piece = RankPiecePath(plan, mesh, comm.rank());
  Status s = query::RunDistributedQuery(comm, step, figures->iso, plan.query_options,
                                        raster ? raster.get() : mesh_sink, &figures->result);
  if (s.ok() && raster) {
    render::CompositeStats composite;
    s = plan.image->Write(ctx.fs, raster.get(), &comm, &composite);
    if (s.ok()) {
      auto seconds = GatherImageSeconds(comm, {raster->rasterization_seconds(), composite.seconds});
      s = seconds.status();
      if (s.ok()) figures->image = std::move(*seconds);
    }
  }
  if (s.ok() && plan.distributed && !plan.count_only) {
    s = plan.gather ? GatherMesh(plan, comm, ctx, mesh)
                    : WritePiecesIndex(comm, ctx, mesh, figures->timestep, figures->iso, figures->result);
  }
  // A failed run leaves no piece, and a gather leaves only the gathered mesh.
  if (plan.distributed && !plan.count_only && (!s.ok() || plan.gather)) (void)ctx.fs->RemoveFile(piece);
  return s;
}

void Report(const QueryPlan& plan, std::ostream& os, int ranks, const QueryFigures& f) {
  if (plan.json) {
    os << QueryFiguresJson(f, plan.distributed) << "\n";
  } else if (plan.stats) {
    PrintQueryFigures(os, f, plan.distributed);
  } else {
    const QueryStats& s = plan.distributed ? f.result.total : f.result.local;
    const std::string mesh = MeshPath(plan.out, plan.several(), f.timestep, f.iso);
    os << "t=" << f.timestep << " iso=" << f.iso << ": " << s.triangles << " triangles, " << s.vertices << " vertices";
    if (!plan.count_only) {
      os << " -> " << (!plan.distributed ? mesh
                       : plan.gather      ? mesh + " (gathered from " + std::to_string(ranks) + " ranks)"
                                          : mesh + ".pieces.json (" + std::to_string(ranks) + " pieces)");
    }
    os << "\n";
  }
}

// One rank's whole run: every (t, λ) of the plan. Rank 0 prints the report.
Status RunRank(const QueryPlan& plan, Communicator& comm, CommandContext& ctx) {
  std::ostream& report = plan.out == "-" ? ctx.err : ctx.out;  // keep stdout clean for the mesh
  for (int64_t t : plan.steps) {
    VOXSTORE_ASSIGN_OR_RETURN(query::RankStep step, query::OpenRankStep(comm, *plan.opened, t, {plan.file_options}));
    for (double iso : plan.isos) {
      QueryFigures figures{.timestep = t, .iso = iso};
      VOXSTORE_RETURN_IF_ERROR(RunOneQuery(plan, comm, ctx, *step.partition, &figures));
      if (comm.rank() == 0) Report(plan, report, comm.size(), figures);
    }
  }
  return Status::Ok();
}

// How many ranks share this machine's cores: the in-process ranks, or under mpirun the ranks the
// launcher started on this node (Open MPI's OMPI_COMM_WORLD_LOCAL_SIZE; the whole world when unset).
int RanksOnThisMachine(const Communicator* world, int partitions) {
  if (world == nullptr) return partitions;
  const char* local = std::getenv("OMPI_COMM_WORLD_LOCAL_SIZE");
  const int n = local ? std::atoi(local) : 0;
  return n > 0 ? n : world->size();
}

// A rank's triangulation threads by default: its share of this machine's cores, and no more than
// the cores it may run on (mpirun binds each rank of a 1- or 2-rank run to one core).
int DefaultRankThreads(const Communicator* world, int partitions) {
  int threads = std::max(1, ResolveThreads(0) / RanksOnThisMachine(world, partitions));
  cpu_set_t allowed;
  if (sched_getaffinity(0, sizeof allowed, &allowed) == 0) threads = std::min(threads, std::max(1, CPU_COUNT(&allowed)));
  return threads;
}

// Runs `ranks` ranks as threads of this process; the statuses agree, so the first is returned.
Status RunRanksInProcess(const QueryPlan& plan, int ranks, CommandContext& ctx) {
  auto comms = MakeInProcessCommunicators(ranks, kRankTimeout);
  std::vector<Status> statuses(static_cast<size_t>(ranks));
  std::vector<std::thread> threads;
  for (int r = 0; r < ranks; ++r) {
    threads.emplace_back([&, r] { statuses[static_cast<size_t>(r)] = RunRank(plan, *comms[static_cast<size_t>(r)], ctx); });
  }
  for (auto& t : threads) t.join();
  return statuses[0];
}

}  // namespace

int RunQuery(const std::vector<std::string>& args, CommandContext& ctx) {
  po::options_description options("query options");
  std::string timesteps, isos, io, budget, units;
  QueryPlan plan;
  options.add_options()
      ("store", po::value(&plan.store)->required(), "store directory")
      ("timestep", po::value(&timesteps)->default_value("0"), "time step T or range A:B")
      ("iso", po::value(&isos)->required(), "isovalue λ, list a,b,c or sweep A:B:STEP")
      ("out", po::value(&plan.out), "mesh to write, format by extension: .stl (binary), .obj, .glb (binary glTF), "
                                    "else PLY ('-': PLY to stdout); several queries add _t<T>_iso<λ>; "
                                    "a partitioned store writes one piece per rank, OUT with .<rank> before .ply, "
                                    "and OUT.pieces.json")
      ("gather", po::bool_switch(&plan.gather), "partitioned store: gather the ranks' pieces into the one mesh OUT")
      ("count-only", po::bool_switch(&plan.count_only), "count triangles, write nothing (the default without --out)")
      ("normals", po::bool_switch(&plan.query_options.normals), "write per-vertex normals from the gradient")
      ("units", po::value(&units)->default_value("voxel"), "mesh coordinates: voxel (grid indices) or world (the "
                                                           "source's spacing, origin and orientation; `info` shows them)")
      ("io", po::value(&io)->default_value("direct"), "brick reads: direct, mmap or buffered")
      ("drop-cache", po::bool_switch(&plan.drop_cache), "drop the brick file's cached pages before each query (cold cache)")
      ("threads", po::value(&plan.query_options.threads)->default_value(0), "triangulation threads per rank (0 = all cores; ranks on one machine share them, and a rank bound to cores uses only those)")
      ("memory-budget", po::value(&budget)->default_value("1G"), "memory of a query: read buffers, records in flight, mesh merging")
      ("stats", po::bool_switch(&plan.stats), "print per-query statistics (per rank and the load balance when partitioned)")
      ("json", po::bool_switch(&plan.json), "print one JSON object per query");
  QueryImageArgs image_args;
  AddQueryImageOptions(&options, &image_args);
  po::variables_map vm;
  bool help = false;
  if (!ParseCommandLine("query", options, args, ctx, &vm, &help)) return 2;
  if (help) return 0;

  auto steps = ParseIntRange("timestep", timesteps);
  if (!steps.ok()) return ReportError("query", steps.status(), ctx);
  plan.steps = *steps;
  auto values = ParseValueSweep("iso", isos);
  if (!values.ok()) return ReportError("query", values.status(), ctx);
  plan.isos = *values;
  auto file_options = ParseIoMode(io);
  if (!file_options.ok()) return ReportError("query", file_options.status(), ctx);
  plan.file_options = *file_options;
  auto bytes = ParseByteSize("memory-budget", budget);
  if (!bytes.ok()) return ReportError("query", bytes.status(), ctx);
  plan.query_options.memory_budget = *bytes;
  if (plan.out.empty()) plan.count_only = true;
  auto image = QueryImage::Open(ctx.fs, image_args);
  if (!image.ok()) return ReportError("query", image.status(), ctx);
  plan.image = image->get();
  if (plan.image && plan.several()) {
    return ReportError("query", Status::InvalidArgument("--image: one image per run; give one time step and one isovalue"), ctx);
  }

  auto store = Store::Open(plan.store, ctx.fs);
  if (!store.ok()) return ReportError("query", store.status(), ctx);
  plan.opened = store->get();
  auto description = (*store)->Describe();
  if (!description.ok()) return ReportError("query", description.status(), ctx);
  const ScalarType type = description->volume.type;
  if (units == "world") {
    plan.voxel_to_world = VoxelToWorld(description->volume);
  } else if (units != "voxel") {
    return ReportError("query", Status::InvalidArgument("--units '" + units + "': expected voxel or world"), ctx);
  }
  for (double iso : plan.isos) {
    if (Status s = ValidateIsovalue(iso, type); !s.ok()) return ReportError("query", s, ctx);
  }
  if (plan.out == "-" && plan.several()) {
    return ReportError("query", Status::InvalidArgument("--out -: only one mesh can go to stdout"), ctx);
  }
  const int partitions = description->partitions;
  // Under mpirun the world's ranks answer, one per partition; otherwise threads do.
  const std::unique_ptr<Communicator> world = WorldCommunicator();
  plan.distributed = world != nullptr || partitions > 1;
  if (plan.distributed && plan.out == "-") {
    return ReportError("query", Status::InvalidArgument("--out -: several ranks write one piece each; "
                                                        "name a file (with --gather for one mesh)"), ctx);
  }
  if (plan.distributed && !plan.count_only && query::MeshFormatOf(plan.out) != "ply") {
    return ReportError("query", Status::InvalidArgument("--out " + plan.out + ": the ranks' pieces are PLY; "
                                                        "name a .ply file"), ctx);
  }
  if (plan.gather && (!plan.distributed || plan.count_only)) {
    return ReportError("query", Status::InvalidArgument("--gather: needs several ranks (a partitioned store or mpirun) and --out"), ctx);
  }
  if (plan.distributed && plan.query_options.threads == 0) {
    plan.query_options.threads = DefaultRankThreads(world.get(), partitions);
  }
  const Status s = world ? RunRank(plan, *world, ctx) : RunRanksInProcess(plan, partitions, ctx);
  if (!s.ok()) {
    // One write per line, so the lines of ranks sharing a terminal do not interleave.
    ctx.err << ("voxstore query: " + s.message() + "\n") << std::flush;
    return 1;
  }
  return 0;
}

}  // namespace voxstore::tools
