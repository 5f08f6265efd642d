#include "query/distributed_query.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <optional>
#include <type_traits>

#include "index/partition/span_space_striping.h"
#include "index/store/store_step.h"
#include "storage/base/endian.h"

namespace voxstore::query {
namespace {

// Communicator tags of this file (100-199).
constexpr int kTagOpen = 100;
constexpr int kTagQuery = 101;
constexpr int kTagStats = 102;
constexpr int kTagStatsDone = 103;
constexpr int kTagPieceInfo = 110;
constexpr int kTagPieceOpen = 111;
constexpr int kTagPull = 112;
constexpr int kTagChunk = 113;
constexpr int kTagGatherDone = 114;

// What a rank reports to rank 0 after its query.
struct WireStats {
  uint64_t stored_metacells;
  QueryStats stats;
};
static_assert(std::is_trivially_copyable_v<WireStats>);

template <typename T>
std::vector<std::byte> ToBytes(const T& value) {
  std::vector<std::byte> bytes(sizeof(T));
  std::memcpy(bytes.data(), &value, sizeof(T));
  return bytes;
}

template <typename T>
Result<T> FromBytes(const std::vector<std::byte>& bytes, int from) {
  if (bytes.size() != sizeof(T)) return Status::Corruption("rank " + std::to_string(from) + ": malformed message");
  T value;
  std::memcpy(&value, bytes.data(), sizeof(T));
  return value;
}

void Accumulate(const QueryStats& s, QueryStats* total) {
  total->active_metacells += s.active_metacells;
  total->ranges += s.ranges;
  total->bytes_read += s.bytes_read;
  total->active_bytes += s.active_bytes;
  total->requests += s.requests;
  total->triangles += s.triangles;
  total->vertices += s.vertices;
  total->active_cells += s.active_cells;
  total->retrieval_seconds = std::max(total->retrieval_seconds, s.retrieval_seconds);
  total->triangulation_seconds = std::max(total->triangulation_seconds, s.triangulation_seconds);
  total->output_seconds = std::max(total->output_seconds, s.output_seconds);
  total->total_seconds = std::max(total->total_seconds, s.total_seconds);
}

// --- Pieces: the PLY files PlyWriter writes (query/ply_writer.h), read in chunks.

constexpr size_t kFaceBytes = 1 + 3 * sizeof(int32_t);

struct PieceInfo {
  uint64_t vertices = 0, triangles = 0;
  uint8_t normals = 0;
};

class PieceReader {
 public:
  static Result<PieceReader> Open(FileSystem* fs, const std::string& path) {
    VOXSTORE_ASSIGN_OR_RETURN(auto file, fs->NewReadableFile(path));
    std::string head(std::min<uint64_t>(file->Size(), 1024), '\0');
    VOXSTORE_ASSIGN_OR_RETURN(size_t got, file->ReadAt(0, head.data(), head.size()));
    head.resize(got);
    const size_t end = head.find("end_header\n");
    auto bad = [&](const std::string& what) { return Status::Corruption(path + ": " + what); };
    if (head.rfind("ply\nformat binary_little_endian 1.0\n", 0) != 0 || end == std::string::npos) {
      return bad("not a binary little-endian PLY piece");
    }
    PieceReader reader(std::move(file), path);
    reader.data_offset_ = end + std::string("end_header\n").size();
    unsigned long long v = 0, f = 0;
    const size_t pv = head.find("element vertex "), pf = head.find("element face ");
    if (pv == std::string::npos || pf == std::string::npos || std::sscanf(head.c_str() + pv, "element vertex %llu", &v) != 1 ||
        std::sscanf(head.c_str() + pf, "element face %llu", &f) != 1) {
      return bad("PLY header without vertex and face counts");
    }
    reader.info_ = {v, f, static_cast<uint8_t>(head.find("property float nx") != std::string::npos)};
    reader.vertex_bytes_ = (reader.info_.normals ? 6 : 3) * sizeof(float);
    const uint64_t expected = reader.data_offset_ + v * reader.vertex_bytes_ + f * kFaceBytes;
    if (reader.file_->Size() != expected) {
      return bad("holds " + std::to_string(reader.file_->Size()) + " bytes, its header announces " +
                 std::to_string(expected));
    }
    return reader;
  }

  const PieceInfo& info() const { return info_; }
  size_t vertex_bytes() const { return vertex_bytes_; }

  // The next (up to) `max_bytes` worth of vertices ('v') or faces ('f'), raw as stored.
  Result<std::vector<std::byte>> Next(char what, size_t max_bytes) {
    const bool vertices = what == 'v';
    const size_t item = vertices ? vertex_bytes_ : kFaceBytes;
    uint64_t& next = vertices ? next_vertex_ : next_face_;
    const uint64_t total = vertices ? info_.vertices : info_.triangles;
    const uint64_t n = std::min<uint64_t>(total - next, std::max<size_t>(1, max_bytes / item));
    const uint64_t offset = data_offset_ + (vertices ? next * item : info_.vertices * vertex_bytes_ + next * item);
    std::vector<std::byte> bytes(n * item);
    VOXSTORE_ASSIGN_OR_RETURN(size_t got, file_->ReadAt(offset, bytes.data(), bytes.size()));
    if (got != bytes.size()) return Status::IOError(path_ + ": short read at byte " + std::to_string(offset));
    next += n;
    return bytes;
  }

 private:
  PieceReader(std::unique_ptr<ReadableFile> file, std::string path) : file_(std::move(file)), path_(std::move(path)) {}
  std::unique_ptr<ReadableFile> file_;
  std::string path_;
  PieceInfo info_;
  uint64_t data_offset_ = 0;
  size_t vertex_bytes_ = 0;
  uint64_t next_vertex_ = 0, next_face_ = 0;
};

// A chunk as it travels: one byte (0 = data follows, 1 = an error message follows).
std::vector<std::byte> ChunkMessage(const Result<std::vector<std::byte>>& chunk) {
  std::vector<std::byte> message(1, std::byte{chunk.ok() ? uint8_t{0} : uint8_t{1}});
  if (chunk.ok()) {
    message.insert(message.end(), chunk.value().begin(), chunk.value().end());
  } else {
    const std::string& text = chunk.status().message();
    const auto* p = reinterpret_cast<const std::byte*>(text.data());
    message.insert(message.end(), p, p + text.size());
  }
  return message;
}

// Where rank k's vertex run starting at local index `local` landed in the sink.
struct VertexRun {
  uint64_t local = 0, global = 0;
};

// Rank 0's side of GatherPieces.
class PieceCollector {
 public:
  PieceCollector(Communicator& comm, PieceReader* own, std::vector<PieceInfo> infos, size_t chunk_bytes,
                 MeshSink* sink)
      : comm_(comm), own_(own), infos_(std::move(infos)), chunk_bytes_(chunk_bytes), sink_(sink),
        runs_(infos_.size()) {}

  Status Run() {
    for (const PieceInfo& info : infos_) {
      if (info.normals != infos_[0].normals) return Status::InvalidArgument("pieces differ in having normals");
    }
    VOXSTORE_RETURN_IF_ERROR(Phase('v'));
    VOXSTORE_RETURN_IF_ERROR(Phase('f'));
    return sink_->Finish();
  }

 private:
  Result<std::vector<std::byte>> Pull(int rank, char what) {
    if (rank == 0) return own_->Next(what, chunk_bytes_);
    const std::byte request{static_cast<uint8_t>(what)};
    VOXSTORE_RETURN_IF_ERROR(comm_.Send(rank, kTagPull, std::span<const std::byte>(&request, 1)));
    VOXSTORE_ASSIGN_OR_RETURN(std::vector<std::byte> message, comm_.Receive(rank, kTagChunk));
    if (message.empty()) return Status::Corruption("rank " + std::to_string(rank) + ": empty chunk message");
    if (message[0] != std::byte{0}) {
      return Status::IOError("rank " + std::to_string(rank) + ": " +
                             std::string(reinterpret_cast<const char*>(message.data()) + 1, message.size() - 1));
    }
    message.erase(message.begin());
    return message;
  }

  Status Phase(char what) {
    const bool vertices = what == 'v';
    const size_t p = infos_.size();
    std::vector<uint64_t> done(p, 0);
    for (bool more = true; more;) {
      more = false;
      for (size_t k = 0; k < p; ++k) {
        const uint64_t total = vertices ? infos_[k].vertices : infos_[k].triangles;
        if (done[k] == total) continue;
        VOXSTORE_ASSIGN_OR_RETURN(std::vector<std::byte> chunk, Pull(static_cast<int>(k), what));
        const uint64_t n = chunk.size() / (vertices ? own_->vertex_bytes() : kFaceBytes);
        if (n == 0 || done[k] + n > total) {
          return Status::Corruption("rank " + std::to_string(k) + ": piece chunk does not match its header");
        }
        VOXSTORE_RETURN_IF_ERROR(vertices ? AddVertices(k, done[k], chunk, n) : AddTriangles(k, chunk, n));
        done[k] += n;
        more = more || done[k] < total;
      }
    }
    return Status::Ok();
  }

  Status AddVertices(size_t k, uint64_t local, const std::vector<std::byte>& chunk, uint64_t n) {
    const bool normals = infos_[0].normals != 0;
    const size_t floats = normals ? 6 : 3;
    positions_.resize(3 * n);
    normals_.resize(normals ? 3 * n : 0);
    const char* raw = reinterpret_cast<const char*>(chunk.data());
    for (uint64_t i = 0; i < n; ++i) {
      for (int c = 0; c < 3; ++c) {
        positions_[3 * i + c] = LoadLE<float>(raw + (i * floats + c) * sizeof(float));
        if (normals) normals_[3 * i + c] = LoadLE<float>(raw + (i * floats + 3 + c) * sizeof(float));
      }
    }
    runs_[k].push_back({local, next_global_});
    next_global_ += n;
    return sink_->AddVertices(positions_, normals_);
  }

  Status AddTriangles(size_t k, const std::vector<std::byte>& chunk, uint64_t n) {
    indices_.resize(3 * n);
    const char* raw = reinterpret_cast<const char*>(chunk.data());
    const auto& runs = runs_[k];
    for (uint64_t i = 0; i < n; ++i) {
      const char* face = raw + i * kFaceBytes;
      if (static_cast<uint8_t>(face[0]) != 3) return Status::Corruption("rank " + std::to_string(k) + ": non-triangle face");
      for (int c = 0; c < 3; ++c) {
        const int32_t local = LoadLE<int32_t>(face + 1 + c * sizeof(int32_t));
        if (local < 0 || static_cast<uint64_t>(local) >= infos_[k].vertices) {
          return Status::Corruption("rank " + std::to_string(k) + ": vertex index " + std::to_string(local) +
                                    " out of range");
        }
        const auto run = std::upper_bound(runs.begin(), runs.end(), static_cast<uint64_t>(local),
                                          [](uint64_t v, const VertexRun& r) { return v < r.local; }) - 1;
        indices_[3 * i + c] = static_cast<uint32_t>(run->global + (static_cast<uint64_t>(local) - run->local));
      }
    }
    return sink_->AddTriangles(indices_);
  }

  Communicator& comm_;
  PieceReader* own_;
  std::vector<PieceInfo> infos_;
  size_t chunk_bytes_;
  MeshSink* sink_;
  std::vector<std::vector<VertexRun>> runs_;
  uint64_t next_global_ = 0;
  std::vector<float> positions_, normals_;
  std::vector<uint32_t> indices_;
};

// A non-root rank's side: answer pulls until rank 0 says stop ('x').
Status ServePulls(Communicator& comm, PieceReader* reader, size_t chunk_bytes) {
  for (;;) {
    VOXSTORE_ASSIGN_OR_RETURN(std::vector<std::byte> request, comm.Receive(0, kTagPull));
    const char what = request.size() == 1 ? static_cast<char>(request[0]) : '?';
    if (what == 'x') return Status::Ok();
    const auto chunk = what == 'v' || what == 'f' ? reader->Next(what, chunk_bytes)
                                                  : Result<std::vector<std::byte>>(Status::Corruption("bad pull request"));
    VOXSTORE_RETURN_IF_ERROR(comm.Send(0, kTagChunk, ChunkMessage(chunk)));
  }
}

}  // namespace

Result<RankStep> OpenRankStep(Communicator& comm, const Store& store, int64_t timestep, const OpenStepOptions& options) {
  RankStep mine;
  Status status;
  auto step = store.OpenStep(timestep, options);
  if (!step.ok()) {
    status = step.status();
  } else if (const index::StoreStep& opened = index::AsStoreStep(**step); opened.partitions() != comm.size()) {
    status = Status::InvalidArgument("store " + store.path() + " has " + std::to_string(opened.partitions()) +
                                     " partition(s); run " + std::to_string(opened.partitions()) + " rank(s), not " +
                                     std::to_string(comm.size()));
  } else {
    auto partition = opened.Partition(comm.rank());
    status = partition.status();
    if (partition.ok()) mine = RankStep{std::move(*step), *partition};
  }
  VOXSTORE_RETURN_IF_ERROR(AgreeOnStatus(comm, kTagOpen, status));
  return mine;
}

Status RunDistributedQuery(Communicator& comm, const index::TimeStep& step, double iso, const QueryOptions& options,
                           MeshSink* sink, DistributedQueryResult* result) {
  *result = DistributedQueryResult{};
  const Status local = RunIsosurfaceQuery(step, iso, options, sink, &result->local);
  VOXSTORE_RETURN_IF_ERROR(AgreeOnStatus(comm, kTagQuery, local));
  const WireStats mine{step.entry.stats.metacells, result->local};
  auto gathered = GatherToRoot(comm, kTagStats, ToBytes(mine));
  Status decoded = gathered.status();
  if (gathered.ok() && comm.rank() == 0) {
    BalanceStats& b = result->balance;
    b.min_active = UINT64_MAX;
    for (size_t k = 0; k < gathered->size() && decoded.ok(); ++k) {
      auto wire = FromBytes<WireStats>((*gathered)[k], static_cast<int>(k));
      if (!wire.ok()) {
        decoded = wire.status();
        break;
      }
      result->ranks.push_back(wire->stats);
      Accumulate(wire->stats, &result->total);
      b.metacells += wire->stored_metacells;
      b.max_active = std::max(b.max_active, wire->stats.active_metacells);
      b.min_active = std::min(b.min_active, wire->stats.active_metacells);
    }
    b.bound = index::BalanceBound(b.metacells, comm.size());
  }
  return AgreeOnStatus(comm, kTagStatsDone, decoded);
}

Status GatherPieces(Communicator& comm, FileSystem* fs, const std::string& piece_path, MeshSink* root_sink,
                    size_t chunk_bytes) {
  auto reader = PieceReader::Open(fs, piece_path);
  const PieceInfo info = reader.ok() ? reader->info() : PieceInfo{};
  auto infos = GatherToRoot(comm, kTagPieceInfo, ToBytes(info));
  Status opened = reader.ok() ? infos.status() : reader.status();
  std::vector<PieceInfo> decoded;
  if (opened.ok() && comm.rank() == 0) {
    for (size_t k = 0; k < infos->size() && opened.ok(); ++k) {
      auto one = FromBytes<PieceInfo>((*infos)[k], static_cast<int>(k));
      opened = one.status();
      if (one.ok()) decoded.push_back(*one);
    }
  }
  VOXSTORE_RETURN_IF_ERROR(AgreeOnStatus(comm, kTagPieceOpen, opened));
  Status mine;
  if (comm.rank() == 0) {
    mine = PieceCollector(comm, &*reader, std::move(decoded), chunk_bytes, root_sink).Run();
    const std::byte stop{static_cast<uint8_t>('x')};
    for (int k = 1; k < comm.size(); ++k) {
      Status sent = comm.Send(k, kTagPull, std::span<const std::byte>(&stop, 1));
      if (mine.ok()) mine = sent;
    }
  } else {
    mine = ServePulls(comm, &*reader, chunk_bytes);
  }
  return AgreeOnStatus(comm, kTagGatherDone, mine);
}

}  // namespace voxstore::query
