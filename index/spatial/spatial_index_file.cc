#include "index/spatial/spatial_index_file.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <vector>

#include "storage/base/checksum.h"
#include "storage/base/endian.h"

namespace voxstore::index {
namespace {

constexpr char kMagic[8] = {'V', 'X', 'S', 'P', 'A', 'T', 'L', '1'};
constexpr char kEndMagic[8] = {'V', 'X', 'S', 'P', 'A', 'E', 'N', 'D'};
constexpr uint32_t kVersion = 2;  // 2: the BONO tree as ranges only (VXBONO02)
constexpr size_t kHeaderBytes = 64;
constexpr size_t kFooterBytes = 16;
constexpr size_t kChunkTargetBytes = 2048;

struct Header {
  int b = 8;
  ScalarType type = ScalarType::kUint8;
  uint64_t blocks = 0, bono_bytes = 0, per_chunk = 1, records = 0;
};

size_t RecordBytes(int b, ScalarType type) { return BlockOctree::SerializedBytes(b, type); }
uint64_t PerChunk(int b, ScalarType type) { return std::max<uint64_t>(1, kChunkTargetBytes / RecordBytes(b, type)); }
uint64_t Chunks(const Header& h) { return (h.records + h.per_chunk - 1) / h.per_chunk; }

void EncodeHeader(const Header& h, char* p) {
  std::memset(p, 0, kHeaderBytes);
  std::memcpy(p, kMagic, 8);
  StoreLE<uint32_t>(p + 8, kVersion);
  StoreLE<uint32_t>(p + 12, static_cast<uint32_t>(h.b));
  StoreLE<uint32_t>(p + 16, static_cast<uint32_t>(h.type));
  StoreLE<uint64_t>(p + 24, h.blocks);
  StoreLE<uint64_t>(p + 32, h.bono_bytes);
  StoreLE<uint64_t>(p + 40, h.per_chunk);
  StoreLE<uint64_t>(p + 48, h.records);
  StoreLE<uint64_t>(p + 56, Checksum64(p, 56));
}

Result<Header> DecodeHeader(const char* p, const std::string& what) {
  if (std::memcmp(p, kMagic, 8) != 0) return Status::Corruption(what + ": not a spatial index file (bad magic)");
  if (!ChecksumMatches(LoadLE<uint64_t>(p + 56), p, 56)) return Status::Corruption(what + ": header checksum mismatch");
  if (LoadLE<uint32_t>(p + 8) != kVersion) {
    return Status::Unsupported(what + ": spatial index version " + std::to_string(LoadLE<uint32_t>(p + 8)) +
                               ", expected " + std::to_string(kVersion));
  }
  Header h;
  h.b = static_cast<int>(LoadLE<uint32_t>(p + 12));
  h.type = static_cast<ScalarType>(LoadLE<uint32_t>(p + 16));
  h.blocks = LoadLE<uint64_t>(p + 24);
  h.bono_bytes = LoadLE<uint64_t>(p + 32);
  h.per_chunk = LoadLE<uint64_t>(p + 40);
  h.records = LoadLE<uint64_t>(p + 48);
  return h;
}

template <typename T>
void EncodeRecord(const BlockOctree& tree, char* p) {
  for (const ValueRange& r : tree.nodes()) {
    StoreRangeLE<T>(r, p);
    p += 2 * sizeof(T);
  }
}

template <typename T>
BlockOctree DecodeRecord(int b, const char* p) {
  std::array<ValueRange, BlockOctree::kMaxNodes> nodes;
  const int count = BlockOctree::NodeCount(b);
  for (int i = 0; i < count; ++i, p += 2 * sizeof(T)) nodes[i] = LoadRangeLE<T>(p);
  return BlockOctree::FromNodes(b, {nodes.data(), static_cast<size_t>(count)});
}

Status ReadExactly(const ReadableFile& file, uint64_t offset, char* out, size_t n) {
  VOXSTORE_ASSIGN_OR_RETURN(size_t got, file.ReadAt(offset, out, n));
  if (got != n) return Status::Corruption(file.path() + ": truncated (" + std::to_string(n) + " bytes at " +
                                          std::to_string(offset) + " expected)");
  return Status::Ok();
}

}  // namespace

std::string SpatialIndexFileName(int b) { return "spatial" + std::to_string(b) + ".vxs"; }

Result<SpatialIndexSummary> WriteSpatialIndexFile(FileSystem* fs, const std::string& path,
                                                  const BlockFileReader& blocks, Progress* progress) {
  const BlockGrid& grid = blocks.grid();
  const int b = grid.b();
  const ScalarType type = blocks.type();
  const uint64_t count = static_cast<uint64_t>(grid.total());
  std::vector<ValueRange> ranges(count);
  for (uint32_t id = 0; id < count; ++id) {
    ranges[id] = {static_cast<float>(blocks.entry(id).vmin), static_cast<float>(blocks.entry(id).vmax)};
  }
  const std::string bono = BonoTree::Build(grid.counts(), ranges).Serialize(type);
  std::vector<uint32_t> stored;  // the non-constant blocks, whose octrees are stored
  for (uint32_t id = 0; id < count; ++id) {
    if (ranges[id].vmin < ranges[id].vmax) stored.push_back(id);
  }
  const Header header{b, type, count, bono.size(), PerChunk(b, type), stored.size()};
  const uint64_t chunks = Chunks(header);

  const std::string tmp = path + ".tmp";
  VOXSTORE_ASSIGN_OR_RETURN(auto file, fs->NewWritableFile(tmp));
  char header_bytes[kHeaderBytes];
  EncodeHeader(header, header_bytes);
  VOXSTORE_RETURN_IF_ERROR(file->Append(header_bytes, kHeaderBytes));
  VOXSTORE_RETURN_IF_ERROR(file->Append(bono.data(), bono.size()));

  const size_t record = RecordBytes(b, type);
  std::vector<float> values(grid.ValueCount());
  std::string chunk;
  std::string table(chunks * 8, '\0');
  progress->Start(stored.size());
  for (uint64_t c = 0; c < chunks; ++c) {
    const uint64_t first = c * header.per_chunk, last = std::min<uint64_t>(stored.size(), first + header.per_chunk);
    chunk.assign((last - first) * record, '\0');
    for (uint64_t r = first; r < last; ++r) {
      VOXSTORE_RETURN_IF_ERROR(blocks.ReadBlockAsFloat(stored[r], values.data()));
      const BlockOctree tree = BlockOctree::Build(values.data(), b, grid.CellExtent(stored[r]));
      VisitScalarType(type, [&]<typename T>() { EncodeRecord<T>(tree, &chunk[(r - first) * record]); });
    }
    StoreLE<uint64_t>(&table[c * 8], Checksum64(chunk.data(), chunk.size()));
    VOXSTORE_RETURN_IF_ERROR(file->Append(chunk.data(), chunk.size()));
    progress->Advance(last - first);
    if (progress->Cancelled()) return Status::Cancelled(path + ": spatial index writing cancelled");
  }
  VOXSTORE_RETURN_IF_ERROR(file->Append(table.data(), table.size()));
  char footer[kFooterBytes];
  StoreLE<uint64_t>(footer, Checksum64(table.data(), table.size()));
  std::memcpy(footer + 8, kEndMagic, 8);
  VOXSTORE_RETURN_IF_ERROR(file->Append(footer, kFooterBytes));
  const SpatialIndexSummary summary{bono.size(), stored.size() * record, file->Size()};
  VOXSTORE_RETURN_IF_ERROR(file->Sync());
  VOXSTORE_RETURN_IF_ERROR(file->Close());
  VOXSTORE_RETURN_IF_ERROR(fs->RenameFile(tmp, path));
  VOXSTORE_RETURN_IF_ERROR(fs->SyncDir(ParentDir(path)));
  return summary;
}

Result<std::unique_ptr<SpatialIndexFile>> SpatialIndexFile::Open(FileSystem* fs, const std::string& path,
                                                                 const BlockGrid& grid, ScalarType type) {
  std::unique_ptr<SpatialIndexFile> f(new SpatialIndexFile());
  VOXSTORE_ASSIGN_OR_RETURN(f->file_, fs->NewReadableFile(path));
  const ReadableFile& file = *f->file_;
  const uint64_t size = file.Size();
  if (size < kHeaderBytes + kFooterBytes) {
    return Status::Corruption(path + ": truncated (" + std::to_string(size) + " bytes, not a spatial index file)");
  }
  char header_bytes[kHeaderBytes];
  VOXSTORE_RETURN_IF_ERROR(ReadExactly(file, 0, header_bytes, kHeaderBytes));
  VOXSTORE_ASSIGN_OR_RETURN(Header h, DecodeHeader(header_bytes, path));
  if (h.b != grid.b() || h.type != type || h.blocks != static_cast<uint64_t>(grid.total())) {
    return Status::Corruption(path + ": describes " + std::to_string(h.blocks) + " blocks of " + std::to_string(h.b) +
                              "^3, expected " + std::to_string(grid.total()) + " blocks of " +
                              std::to_string(grid.b()) + "^3 of " + std::string(ScalarTypeName(type)));
  }
  const uint64_t record = RecordBytes(h.b, h.type);
  // per_chunk is checked before Chunks() divides by it, bono_bytes before the sum (a fuzzed header
  // held 0 records per chunk).
  const bool per_chunk_ok = h.per_chunk == PerChunk(h.b, h.type);
  const uint64_t chunks = per_chunk_ok ? Chunks(h) : 0;
  if (!per_chunk_ok || h.records > h.blocks || h.bono_bytes > size ||
      size != kHeaderBytes + h.bono_bytes + h.records * record + chunks * 8 + kFooterBytes) {
    return Status::Corruption(path + ": holds " + std::to_string(size) + " bytes, which its header does not describe");
  }
  std::string bono(h.bono_bytes, '\0');
  VOXSTORE_RETURN_IF_ERROR(ReadExactly(file, kHeaderBytes, bono.data(), bono.size()));
  VOXSTORE_ASSIGN_OR_RETURN(f->bono_, BonoTree::Parse(bono, path));
  if (f->bono_.counts() != grid.counts()) return Status::Corruption(path + ": BONO tree over another block grid");

  f->records_offset_ = kHeaderBytes + h.bono_bytes;
  std::string table(chunks * 8 + kFooterBytes, '\0');
  VOXSTORE_RETURN_IF_ERROR(ReadExactly(file, f->records_offset_ + h.records * record, table.data(), table.size()));
  const char* footer = table.data() + chunks * 8;
  if (std::memcmp(footer + 8, kEndMagic, 8) != 0 || !ChecksumMatches(LoadLE<uint64_t>(footer), table.data(), chunks * 8)) {
    return Status::Corruption(path + ": chunk table checksum mismatch");
  }
  f->chunk_checksums_.resize(chunks);
  for (uint64_t c = 0; c < chunks; ++c) f->chunk_checksums_[c] = LoadLE<uint64_t>(table.data() + c * 8);
  // The stored (non-constant) blocks, from the BONO leaves' ranges.
  const size_t groups = (h.blocks + 63) / 64;
  f->stored_mask_.assign(groups, 0);
  f->stored_before_.assign(groups, 0);
  for (const BonoTree::Node& n : f->bono_.nodes()) {
    if (n.leaf() && n.range.vmin < n.range.vmax) f->stored_mask_[n.first / 64] |= uint64_t{1} << (n.first % 64);
  }
  uint64_t before = 0;
  for (size_t g = 0; g < groups; ++g) {
    f->stored_before_[g] = before;
    before += static_cast<uint64_t>(__builtin_popcountll(f->stored_mask_[g]));
  }
  if (before != h.records) {
    return Status::Corruption(path + ": " + std::to_string(h.records) + " octrees stored, its BONO tree has " +
                              std::to_string(before) + " non-constant blocks");
  }
  f->b_ = h.b;
  f->type_ = h.type;
  f->per_chunk_ = h.per_chunk;
  f->records_ = h.records;
  f->summary_ = {h.bono_bytes, h.records * record, size};
  return f;
}

Result<std::optional<BlockOctree>> SpatialIndexFile::ReadOctree(uint32_t id) const {
  const uint64_t mask = stored_mask_[id / 64], bit = uint64_t{1} << (id % 64);
  if (!(mask & bit)) return std::optional<BlockOctree>();
  const uint64_t rank = stored_before_[id / 64] + static_cast<uint64_t>(__builtin_popcountll(mask & (bit - 1)));
  const uint64_t record = RecordBytes(b_, type_);
  const uint64_t c = rank / per_chunk_, first = c * per_chunk_, last = std::min(records_, first + per_chunk_);
  char chunk[kChunkTargetBytes + BlockOctree::kMaxNodes * 2 * sizeof(float)];
  const size_t n = (last - first) * record;
  VOXSTORE_RETURN_IF_ERROR(ReadExactly(*file_, records_offset_ + first * record, chunk, n));
  if (!ChecksumMatches(chunk_checksums_[c], chunk, n)) {
    return Status::Corruption(path() + ": octree chunk " + std::to_string(c) + " (the octree of block " +
                              std::to_string(id) + ") checksum mismatch");
  }
  const char* p = chunk + (rank - first) * record;
  return std::optional<BlockOctree>(VisitScalarType(type_, [&]<typename T>() { return DecodeRecord<T>(b_, p); }));
}

}  // namespace voxstore::index
