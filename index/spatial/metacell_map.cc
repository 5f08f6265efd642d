#include "index/spatial/metacell_map.h"

#include <cstring>

#include "storage/base/checksum.h"
#include "storage/base/endian.h"
#include "storage/metacell/metacell_record.h"
#include "storage/store/zstd_frame.h"

namespace voxstore::index {
namespace {

constexpr char kMagic[8] = {'V', 'X', 'M', 'C', 'M', 'A', 'P', '1'};
constexpr char kEndMagic[8] = {'V', 'X', 'M', 'C', 'M', 'E', 'N', 'D'};
constexpr uint32_t kVersion = 1;
constexpr size_t kHeaderBytes = 64;
constexpr size_t kFooterBytes = 16;

struct Header {
  int m = 8;
  ScalarType type = ScalarType::kUint8;
  uint64_t metacells = 0, bono_bytes = 0, held = 0;
  Compression compression = Compression::kNone;
  uint64_t payload_bytes = 0;  // BONO tree and tables, uncompressed
};

uint64_t BitmapWords(uint64_t metacells) { return (metacells + 63) / 64; }
size_t SubBlockBytes(int m, ScalarType type) { return static_cast<size_t>(SubBlockCount(m)) * 2 * ScalarSize(type); }

void EncodeHeader(const Header& h, char* p) {
  std::memset(p, 0, kHeaderBytes);
  std::memcpy(p, kMagic, 8);
  StoreLE<uint32_t>(p + 8, kVersion);
  StoreLE<uint32_t>(p + 12, static_cast<uint32_t>(h.m));
  StoreLE<uint32_t>(p + 16, static_cast<uint32_t>(h.type));
  StoreLE<uint32_t>(p + 20, static_cast<uint32_t>(h.compression));
  StoreLE<uint64_t>(p + 24, h.metacells);
  StoreLE<uint64_t>(p + 32, h.bono_bytes);
  StoreLE<uint64_t>(p + 40, h.held);
  StoreLE<uint64_t>(p + 48, h.payload_bytes);
  StoreLE<uint64_t>(p + 56, Checksum64(p, 56));
}

Result<Header> DecodeHeader(const char* p, const std::string& what) {
  if (std::memcmp(p, kMagic, 8) != 0) return Status::Corruption(what + ": not a metacell map (bad magic)");
  if (!ChecksumMatches(LoadLE<uint64_t>(p + 56), p, 56)) return Status::Corruption(what + ": header checksum mismatch");
  if (LoadLE<uint32_t>(p + 8) != kVersion) {
    return Status::Unsupported(what + ": metacell map version " + std::to_string(LoadLE<uint32_t>(p + 8)) +
                               ", expected " + std::to_string(kVersion));
  }
  Header h;
  h.m = static_cast<int>(LoadLE<uint32_t>(p + 12));
  h.type = static_cast<ScalarType>(LoadLE<uint32_t>(p + 16));
  h.metacells = LoadLE<uint64_t>(p + 24);
  h.bono_bytes = LoadLE<uint64_t>(p + 32);
  h.held = LoadLE<uint64_t>(p + 40);
  h.payload_bytes = LoadLE<uint64_t>(p + 48);
  const uint32_t compression = LoadLE<uint32_t>(p + 20);
  if (compression > static_cast<uint32_t>(Compression::kZstd)) {
    return Status::Corruption(what + ": unknown compression " + std::to_string(compression));
  }
  h.compression = static_cast<Compression>(compression);
  return h;
}

}  // namespace

std::vector<int> SubBlockSizes(int m) {
  std::vector<int> sizes;
  for (int b : {4, 8}) {
    if (b < m) sizes.push_back(b);
  }
  return sizes;
}

int SubBlockCount(int m) { return FirstSubBlock(m, m); }

int FirstSubBlock(int m, int b) {
  int first = 0;
  for (int s : SubBlockSizes(m)) {
    if (s >= b) break;
    first += (m / s) * (m / s) * (m / s);
  }
  return first;
}

void EncodeSubBlockRanges(const char* record, const MetacellGrid& grid, ScalarType type, char* out) {
  const int m = grid.m(), side = m + 1;
  VisitScalarType(type, [&]<typename T>() {
    for (int b : SubBlockSizes(m)) {
      const int n = m / b;
      for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
          for (int i = 0; i < n; ++i) {
            ValueRange r;
            for (int z = k * b; z <= k * b + b; ++z)
              for (int y = j * b; y <= j * b + b; ++y)
                for (int x = i * b; x <= i * b + b; ++x) {
                  r.Extend(static_cast<float>(RecordValue<T>(record, static_cast<size_t>(x + side * (y + side * z)))));
                }
            StoreRangeLE<T>(r, out);
            out += 2 * sizeof(T);
          }
    }
  });
}

ValueRange MetacellMap::SubBlockRange(uint32_t id, int index) const {
  const uint64_t word = held_[id / 64], bit = uint64_t{1} << (id % 64);
  if (!(word & bit)) return ranges_[id];
  const uint64_t rank = held_before_[id / 64] + static_cast<uint64_t>(__builtin_popcountll(word & (bit - 1)));
  const size_t sample = ScalarSize(type_);
  const char* p = sub_blocks_.data() + (rank * static_cast<uint64_t>(sub_count_) + index) * 2 * sample;
  return VisitScalarType(type_, [&]<typename T>() { return LoadRangeLE<T>(p); });
}

Result<MetacellMapSummary> MetacellMap::Write(FileSystem* fs, const std::string& path, const MetacellGrid& grid,
                                              ScalarType type, std::span<const ValueRange> ranges,
                                              std::span<const uint32_t> record_order,
                                              std::span<const char> sub_blocks, Compression compression,
                                              int zstd_level) {
  const uint64_t count = static_cast<uint64_t>(grid.total());
  const std::string bono = BonoTree::Build(grid.counts(), ranges).Serialize(type);
  // The location of each held metacell, then the bitmap and table in id order.
  std::vector<uint32_t> record_of(count, UINT32_MAX);
  for (size_t r = 0; r < record_order.size(); ++r) record_of[record_order[r]] = static_cast<uint32_t>(r);
  const size_t sub_bytes = SubBlockBytes(grid.m(), type);
  std::string table(BitmapWords(count) * 8 + record_order.size() * (4 + sub_bytes), '\0');
  char* locations = table.data() + BitmapWords(count) * 8;
  char* subs = locations + record_order.size() * 4;
  // `stored` counts the non-constant metacells before id: the index of id's sub-blocks.
  for (uint64_t id = 0, held = 0, stored = 0; id < count; ++id) {
    const bool constant = !(ranges[id].vmin < ranges[id].vmax);
    if (record_of[id] != UINT32_MAX) {
      char* word = table.data() + (id / 64) * 8;
      StoreLE<uint64_t>(word, LoadLE<uint64_t>(word) | (uint64_t{1} << (id % 64)));
      StoreLE<uint32_t>(locations + 4 * held, record_of[id]);
      if (sub_bytes > 0) std::memcpy(subs + sub_bytes * held, sub_blocks.data() + sub_bytes * stored, sub_bytes);
      ++held;
    }
    if (!constant) ++stored;
  }
  std::string payload = bono + table;
  const uint64_t payload_bytes = payload.size();
  if (compression == Compression::kZstd) {
    VOXSTORE_ASSIGN_OR_RETURN(payload, CompressZstdFrame(payload, zstd_level));
  }
  char header[kHeaderBytes];
  EncodeHeader({grid.m(), type, count, bono.size(), record_order.size(), compression, payload_bytes}, header);
  char footer[kFooterBytes];
  StoreLE<uint64_t>(footer, Checksum64(payload.data(), payload.size()));
  std::memcpy(footer + 8, kEndMagic, 8);

  const std::string tmp = path + ".tmp";
  VOXSTORE_ASSIGN_OR_RETURN(auto file, fs->NewWritableFile(tmp));
  VOXSTORE_RETURN_IF_ERROR(file->Append(header, kHeaderBytes));
  VOXSTORE_RETURN_IF_ERROR(file->Append(payload.data(), payload.size()));
  VOXSTORE_RETURN_IF_ERROR(file->Append(footer, kFooterBytes));
  const MetacellMapSummary summary{bono.size(), table.size(), file->Size()};
  VOXSTORE_RETURN_IF_ERROR(file->Sync());
  VOXSTORE_RETURN_IF_ERROR(file->Close());
  VOXSTORE_RETURN_IF_ERROR(fs->RenameFile(tmp, path));
  return summary;
}

Result<std::unique_ptr<MetacellMap>> MetacellMap::Open(FileSystem* fs, const std::string& path,
                                                       const MetacellGrid& grid, ScalarType type) {
  VOXSTORE_ASSIGN_OR_RETURN(std::string bytes, ReadFileToString(fs, path));
  if (bytes.size() < kHeaderBytes + kFooterBytes) {
    return Status::Corruption(path + ": truncated (" + std::to_string(bytes.size()) + " bytes, not a metacell map)");
  }
  VOXSTORE_ASSIGN_OR_RETURN(Header h, DecodeHeader(bytes.data(), path));
  const uint64_t count = static_cast<uint64_t>(grid.total());
  if (h.m != grid.m() || h.type != type || h.metacells != count) {
    return Status::Corruption(path + ": describes " + std::to_string(h.metacells) + " metacells of " +
                              std::to_string(h.m) + "^3, expected " + std::to_string(count) + " of " +
                              std::to_string(grid.m()) + "^3 of " + std::string(ScalarTypeName(type)));
  }
  const uint64_t words = BitmapWords(count);
  const size_t sub_bytes = SubBlockBytes(h.m, h.type);
  const uint64_t table_bytes = words * 8 + h.held * (4 + sub_bytes);
  const uint64_t stored_bytes = bytes.size() - kHeaderBytes - kFooterBytes;
  if (h.held > count || h.bono_bytes > h.payload_bytes || h.payload_bytes != h.bono_bytes + table_bytes ||
      (h.compression == Compression::kNone && stored_bytes != h.payload_bytes)) {
    return Status::Corruption(path + ": holds " + std::to_string(bytes.size()) +
                              " bytes, which its header does not describe");
  }
  const char* footer = bytes.data() + kHeaderBytes + stored_bytes;
  if (std::memcmp(footer + 8, kEndMagic, 8) != 0 ||
      !ChecksumMatches(LoadLE<uint64_t>(footer), bytes.data() + kHeaderBytes, stored_bytes)) {
    return Status::Corruption(path + ": checksum mismatch");
  }
  if (h.compression == Compression::kZstd) {
    VOXSTORE_ASSIGN_OR_RETURN(
        std::string payload,
        DecompressZstdFrame({bytes.data() + kHeaderBytes, stored_bytes}, h.payload_bytes, path));
    bytes.replace(kHeaderBytes, stored_bytes, payload);
  }
  const char* table = bytes.data() + kHeaderBytes + h.bono_bytes;
  std::unique_ptr<MetacellMap> map(new MetacellMap());
  VOXSTORE_ASSIGN_OR_RETURN(map->bono_, BonoTree::Parse({bytes.data() + kHeaderBytes, h.bono_bytes}, path));
  if (map->bono_.counts() != grid.counts()) return Status::Corruption(path + ": BONO tree over another grid");
  map->ranges_.resize(count);
  for (const BonoTree::Node& n : map->bono_.nodes()) {
    if (n.leaf()) map->ranges_[n.first] = n.range;
  }
  map->held_.resize(words);
  map->held_before_.resize(words);
  uint64_t before = 0;
  for (uint64_t w = 0; w < words; ++w) {
    map->held_[w] = LoadLE<uint64_t>(table + w * 8);
    map->held_before_[w] = before;
    before += static_cast<uint64_t>(__builtin_popcountll(map->held_[w]));
  }
  if (count % 64 != 0 && (map->held_[words - 1] >> (count % 64)) != 0) {
    return Status::Corruption(path + ": bitmap marks metacells beyond the grid");
  }
  if (before != h.held) {
    return Status::Corruption(path + ": bitmap marks " + std::to_string(before) + " metacells, its header " +
                              std::to_string(h.held));
  }
  map->locations_.resize(h.held);
  for (uint64_t i = 0; i < h.held; ++i) {
    map->locations_[i] = LoadLE<uint32_t>(table + words * 8 + i * 4);
  }
  for (uint64_t id = 0; id < count; ++id) {
    // A held metacell is non-constant: constant ones are never stored in bricks.
    const ValueRange r = map->ranges_[id];
    if (map->RecordOf(static_cast<uint32_t>(id)) && !(r.vmin < r.vmax)) {
      return Status::Corruption(path + ": metacell " + std::to_string(id) + " is held but its range is constant");
    }
  }
  map->sub_blocks_.assign(table + words * 8 + h.held * 4, h.held * sub_bytes);
  map->type_ = h.type;
  map->sub_count_ = SubBlockCount(h.m);
  map->summary_ = {h.bono_bytes, table_bytes, kHeaderBytes + stored_bytes + kFooterBytes};
  return map;
}

}  // namespace voxstore::index
