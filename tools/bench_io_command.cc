// voxstore bench io: the raw sequential read bandwidth of the device a store lives on (direct
// I/O, 1 MiB requests, queue depth 8, on a scratch file of the step's data size) against the
// retrieval bandwidth of real queries over an isovalue sweep, read with direct I/O (cold: the page
// cache is bypassed), in one run, the raw reads and the queries alternating per repeat; and that
// retrieval with one read request in flight against the brick reader's default
// (BrickReaderOptions::requests_in_flight) or --query-depth.
#include <atomic>
#include <cstring>
#include <chrono>
#include <ostream>
#include <random>
#include <thread>

#include "index/step/time_step_reader.h"
#include "query/isosurface_query.h"
#include "storage/base/aligned_buffer.h"
#include "tools/bench_command.h"
#include "tools/cli_values.h"
#include "tools/format.h"

namespace voxstore::tools {
namespace {

namespace po = boost::program_options;
using Clock = std::chrono::steady_clock;

constexpr size_t kRequestBytes = 1 << 20;

Status WriteScratchFile(FileSystem* fs, const std::string& path, uint64_t bytes) {
  VOXSTORE_ASSIGN_OR_RETURN(auto file, fs->NewWritableFile(path, FileOptions{.direct_io = true}));
  AlignedBuffer block(4 * kRequestBytes);
  std::mt19937_64 rng(1);
  for (size_t i = 0; i < block.size(); i += 8) {
    const uint64_t v = rng();
    std::memcpy(block.data() + i, &v, 8);
  }
  for (uint64_t done = 0; done < bytes; done += block.size()) {
    VOXSTORE_RETURN_IF_ERROR(file->Append(block.data(), std::min<uint64_t>(block.size(), bytes - done)));
  }
  VOXSTORE_RETURN_IF_ERROR(file->Sync());
  return file->Close();
}

// Reads the whole file with `depth` threads, each taking the next 1 MiB request: `depth` requests
// in flight over one sequential sweep. Returns MB/s.
Result<double> ReadBandwidth(FileSystem* fs, const std::string& path, int depth) {
  VOXSTORE_ASSIGN_OR_RETURN(auto file, fs->NewReadableFile(path, FileOptions{.direct_io = true}));
  file->DropCache();
  const uint64_t size = file->Size();
  std::atomic<uint64_t> next{0};
  std::atomic<bool> failed{false};
  const auto start = Clock::now();
  std::vector<std::thread> threads;
  for (int i = 0; i < depth; ++i) {
    threads.emplace_back([&] {
      AlignedBuffer buf(kRequestBytes);
      for (uint64_t off; (off = next.fetch_add(kRequestBytes)) < size && !failed;) {
        if (!file->ReadAt(off, buf.data(), kRequestBytes).ok()) failed = true;
      }
    });
  }
  for (auto& t : threads) t.join();
  if (failed) return Status::IOError(path + ": read failed");
  return static_cast<double>(size) / 1e6 / std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

int RunBenchIo(const std::vector<std::string>& args, CommandContext& ctx) {
  po::options_description options("bench io options");
  std::string store, isos, scratch;
  int64_t timestep = 0;
  int repeats = 3, depth = 8, query_depth = BrickReaderOptions().requests_in_flight;
  bool json = false;
  options.add_options()
      ("store", po::value(&store)->required(), "store directory")
      ("timestep", po::value(&timestep)->default_value(0), "time step whose data size and queries are used")
      ("iso", po::value(&isos), "isovalue sweep A:B:STEP (default: 8 values across the data range)")
      ("scratch", po::value(&scratch), "directory for the raw-read scratch file (default: the store, same device)")
      ("repeats", po::value(&repeats)->default_value(3), "runs of each measurement (the median is reported)")
      ("depth", po::value(&depth)->default_value(8), "raw reads in flight")
      ("query-depth", po::value(&query_depth)->default_value(query_depth),
       "brick read requests in flight for the queries")
      ("json", po::bool_switch(&json), "print JSON pairs");
  po::variables_map vm;
  bool help = false;
  if (!ParseCommandLine("bench io", options, args, ctx, &vm, &help)) return 2;
  if (help) return 0;
  auto catalog = Catalog::Open(ctx.fs, store);
  if (!catalog.ok()) return ReportError("bench io", catalog.status(), ctx);
  auto step = index::OpenTimeStep(ctx.fs, *catalog, timestep, FileOptions{.direct_io = true});
  if (!step.ok()) return ReportError("bench io", step.status(), ctx);

  std::vector<double> sweep;
  if (!isos.empty()) {
    auto parsed = ParseValueSweep("iso", isos);
    if (!parsed.ok()) return ReportError("bench io", parsed.status(), ctx);
    sweep = *parsed;
  } else {
    const auto& entries = step->tree.entries();
    double lo = 0, hi = 0;
    for (size_t i = 0; i < entries.size(); ++i) {
      lo = i ? std::min(lo, entries[i].smallest_vmin) : entries[i].smallest_vmin;
      hi = i ? std::max(hi, entries[i].vmax) : entries[i].vmax;
    }
    for (int i = 1; i <= 8; ++i) sweep.push_back(lo + (hi - lo) * i / 9.0);
  }

  const std::string path = JoinPath(scratch.empty() ? store : scratch, "bench-io.tmp");
  const uint64_t bytes = std::max<uint64_t>(step->bricks->file_size(), 64 * kRequestBytes);
  std::vector<double> raw, retrieval;
  auto fail = [&](const Status& why) {
    (void)ctx.fs->RemoveFile(path);
    return ReportError("bench io", why, ctx);
  };
  if (Status s = WriteScratchFile(ctx.fs, path, bytes); !s.ok()) return fail(s);

  // Per repeat: the raw reads, then retrieval with one request in flight (the synchronous reader)
  // and with the reader's default, so that load hits all three alike.
  const int default_depth = std::max(1, query_depth);
  std::vector<double> retrieval_sync;
  QueryOptions qo;
  qo.triangulate = false;
  uint64_t bytes_read = 0;
  for (int r = 0; r < repeats; ++r) {
    auto mbps = ReadBandwidth(ctx.fs, path, depth);
    if (!mbps.ok()) return fail(mbps.status());
    raw.push_back(*mbps);
    for (int in_flight : {1, default_depth}) {
      BrickReaderOptions reader_options;
      reader_options.requests_in_flight = in_flight;
      auto reader =
          BrickFileReader::Open(ctx.fs, step->bricks->path(), FileOptions{.direct_io = true}, reader_options);
      if (!reader.ok()) return fail(reader.status());
      step->bricks = std::move(*reader);
      double seconds = 0;
      bytes_read = 0;
      for (double iso : sweep) {
        QueryStats stats;
        CountingMeshSink sink;
        Status q = query::RunIsosurfaceQuery(*step, iso, qo, &sink, &stats);
        if (!q.ok()) return fail(q);
        seconds += stats.retrieval_seconds;
        bytes_read += stats.bytes_read;
      }
      (in_flight == 1 ? retrieval_sync : retrieval).push_back(seconds > 0 ? bytes_read / 1e6 / seconds : 0);
    }
  }
  (void)ctx.fs->RemoveFile(path);
  if (!json) {
    ctx.out << "store " << store << " t=" << timestep << ": data " << FormatBytes(step->bricks->file_size())
            << "; raw reads of a " << FormatBytes(bytes) << " file, " << depth << " x 1 MiB in flight; "
            << sweep.size() << " queries reading " << FormatBytes(bytes_read) << " per sweep (direct I/O)\n";
  }
  PrintBenchPair({"read bandwidth (raw device vs query retrieval)", Median(raw), Median(retrieval), "MB/s"},
                 json, ctx);
  PrintBenchPair({"query retrieval (1 vs " + std::to_string(default_depth) + " requests in flight)",
                  Median(retrieval_sync), Median(retrieval), "MB/s"},
                 json, ctx);
  return 0;
}

}  // namespace voxstore::tools
