// Serialize / Deserialize of CompactIntervalTree. Byte layout: docs/store_format.md ("Compact interval
// tree"); every integer and endpoint little-endian, endpoints at the store's sample width.
#include <cmath>
#include <cstring>
#include <string>

#include "index/compact_interval_tree.h"
#include "storage/base/checksum.h"
#include "storage/base/endian.h"

namespace voxstore::index {
namespace {

constexpr char kMagic[4] = {'V', 'C', 'I', 'T'};
constexpr uint8_t kVersion = 2;        // version 1: no records-per-chunk field, no chunk summary
constexpr size_t kHeaderBytes = 32;    // magic, version, type, reserved u16, u32 nodes, u32 entries, u64 N, u64 n
constexpr size_t kChunkFieldBytes = 4;  // version 2: u32 records per chunk, after the header
constexpr size_t kFooterBytes = 8;   // u64 Checksum64 of all preceding bytes
constexpr uint8_t kHasLeft = 1, kHasRight = 2;
constexpr uint64_t kMaxRecords = uint64_t{1} << 32;  // metacell ids are uint32

size_t NodeBytes(size_t t) { return t + 1 + 4; }   // T split | u8 children | u32 bricks
size_t EntryBytes(size_t t) { return 2 * t + 4; }  // T vmax | T smallest vmin | u32 records

template <typename U>
void Append(std::string* out, U v) {
  char b[sizeof(U)];
  StoreLE<U>(b, v);
  out->append(b, sizeof(U));
}

class Reader {
 public:
  explicit Reader(std::string_view bytes) : bytes_(bytes) {}
  template <typename U>
  bool Read(U* v) {
    if (bytes_.size() - pos_ < sizeof(U)) return false;
    *v = LoadLE<U>(bytes_.data() + pos_);
    pos_ += sizeof(U);
    return true;
  }
  size_t remaining() const { return bytes_.size() - pos_; }

 private:
  std::string_view bytes_;
  size_t pos_ = 0;
};

using Node = CompactIntervalTree::Node;
using Entry = CompactIntervalTree::Entry;

// Parses the node section (after the header, before the footer). Open bounds (lo, hi) on the values
// of a subtree follow from the splits of its ancestors; checking them guarantees what Query relies on.
template <typename T>
Status ParseNodes(Reader* in, uint32_t node_count, uint32_t entry_count, std::vector<Node>* nodes,
                  std::vector<Entry>* entries, uint64_t* records, const std::string& what) {
  struct Pending {
    int64_t parent;
    bool is_right;
    bool has_lo, has_hi;
    double lo, hi;
  };
  auto bad = [&](size_t node, const std::string& why) {
    return Status::Corruption(what + ": compact interval tree node " + std::to_string(node) + ": " + why);
  };
  std::vector<Pending> pending;
  if (node_count > 0) pending.push_back({-1, false, false, false, 0, 0});
  uint64_t position = 0;
  while (!pending.empty()) {
    const Pending p = pending.back();
    pending.pop_back();
    const size_t index = nodes->size();
    if (index >= node_count) return bad(index, "more nodes than the header's " + std::to_string(node_count));
    T split_raw;
    uint8_t children;
    uint32_t bricks;
    if (!in->Read(&split_raw) || !in->Read(&children) || !in->Read(&bricks)) return bad(index, "truncated");
    const double split = static_cast<double>(split_raw);
    auto inside = [&](double lo_value, double hi_value) {
      return (!p.has_lo || lo_value > p.lo) && (!p.has_hi || hi_value < p.hi);
    };
    if (std::isnan(split) || !inside(split, split)) {
      return bad(index, "split value outside its subtree's range");
    }
    if ((children & ~(kHasLeft | kHasRight)) != 0) return bad(index, "unknown child flags");
    if (bricks == 0 || bricks > entry_count - entries->size()) {
      return bad(index, std::to_string(bricks) + " bricks; expected 1 to the header's remaining entries");
    }
    Node node{split, -1, -1, entries->size(), bricks};
    for (uint32_t j = 0; j < bricks; ++j) {
      T vmax_raw, vmin_raw;
      uint32_t count;
      if (!in->Read(&vmax_raw) || !in->Read(&vmin_raw) || !in->Read(&count)) return bad(index, "truncated");
      const double vmax = static_cast<double>(vmax_raw), vmin = static_cast<double>(vmin_raw);
      if (!(vmin <= split && split <= vmax)) return bad(index, "brick does not contain the split value");
      if (!inside(vmin, vmax)) {
        return bad(index, "brick outside its subtree's range");
      }
      if (j > 0 && !(vmax < entries->back().vmax)) return bad(index, "bricks not in decreasing vmax");
      if (count == 0) return bad(index, "empty brick");
      entries->push_back({vmax, vmin, position, count});
      position += count;
      if (position > kMaxRecords) return bad(index, "more than 2^32 records");
    }
    if (p.parent >= 0) {
      Node& parent = (*nodes)[static_cast<size_t>(p.parent)];
      (p.is_right ? parent.right : parent.left) = static_cast<int64_t>(index);
    }
    nodes->push_back(node);
    // Pre-order: the left child (pushed last) is parsed next, the right one after the left subtree.
    const auto self = static_cast<int64_t>(index);
    if (children & kHasRight) pending.push_back({self, true, true, p.has_hi, split, p.hi});
    if (children & kHasLeft) pending.push_back({self, false, p.has_lo, true, p.lo, split});
  }
  if (nodes->size() != node_count) {
    return Status::Corruption(what + ": compact interval tree has " + std::to_string(nodes->size()) +
                              " nodes; header says " + std::to_string(node_count));
  }
  if (entries->size() != entry_count) {
    return Status::Corruption(what + ": compact interval tree has " + std::to_string(entries->size()) +
                              " entries; header says " + std::to_string(entry_count));
  }
  *records = position;
  return Status::Ok();
}

// Parses the chunk summary (version 2, after the nodes): per brick, the vmins of its records at
// multiples of records_per_chunk, which must be sorted and within the brick's [smallest vmin, vmax].
template <typename T>
Status ParseSummary(Reader* in, uint32_t records_per_chunk, std::vector<Entry>* entries, std::vector<double>* vmins,
                    const std::string& what) {
  for (size_t j = 0; j < entries->size(); ++j) {
    Entry& e = (*entries)[j];
    e.first_boundary = vmins->size();
    const uint64_t n = CompactIntervalTree::BoundaryCount(e.position, e.count, records_per_chunk);
    if (n > in->remaining() / sizeof(T)) {
      return Status::Corruption(what + ": compact interval tree chunk summary truncated at brick " + std::to_string(j));
    }
    double previous = e.smallest_vmin;
    for (uint64_t i = 0; i < n; ++i) {
      T raw{};
      in->Read(&raw);
      const double v = static_cast<double>(raw);
      if (!(previous <= v && v <= e.vmax)) {
        return Status::Corruption(what + ": compact interval tree chunk summary of brick " + std::to_string(j) +
                                  " not sorted within the brick's [smallest vmin, vmax]");
      }
      vmins->push_back(v);
      previous = v;
    }
  }
  return Status::Ok();
}

}  // namespace

uint64_t CompactIntervalTree::SerializedSize() const {
  const size_t t = ScalarSize(type_);
  return kHeaderBytes + kChunkFieldBytes + nodes_.size() * NodeBytes(t) + entries_.size() * EntryBytes(t) +
         boundary_vmins_.size() * t + kFooterBytes;
}

std::string CompactIntervalTree::Serialize() const {
  std::string out;
  out.reserve(SerializedSize());
  out.append(kMagic, sizeof(kMagic));
  Append<uint8_t>(&out, kVersion);
  Append<uint8_t>(&out, static_cast<uint8_t>(type_));
  Append<uint16_t>(&out, 0);
  Append<uint32_t>(&out, static_cast<uint32_t>(nodes_.size()));
  Append<uint32_t>(&out, static_cast<uint32_t>(entries_.size()));
  Append<uint64_t>(&out, distinct_intervals_);
  Append<uint64_t>(&out, distinct_endpoints_);
  Append<uint32_t>(&out, records_per_chunk_);
  VisitScalarType(type_, [&]<typename T>() {
    for (const Node& node : nodes_) {
      Append<T>(&out, static_cast<T>(node.split));
      Append<uint8_t>(&out, static_cast<uint8_t>((node.left >= 0 ? kHasLeft : 0) | (node.right >= 0 ? kHasRight : 0)));
      Append<uint32_t>(&out, static_cast<uint32_t>(node.entry_count));
      for (uint64_t e = node.first_entry; e < node.first_entry + node.entry_count; ++e) {
        Append<T>(&out, static_cast<T>(entries_[e].vmax));
        Append<T>(&out, static_cast<T>(entries_[e].smallest_vmin));
        Append<uint32_t>(&out, static_cast<uint32_t>(entries_[e].count));
      }
    }
    for (double v : boundary_vmins_) Append<T>(&out, static_cast<T>(v));
  });
  Append<uint64_t>(&out, Checksum64(out.data(), out.size()));
  return out;
}

Result<CompactIntervalTree> CompactIntervalTree::Deserialize(std::string_view bytes, ScalarType type,
                                                             const std::string& what) {
  auto corrupt = [&](const std::string& why) { return Status::Corruption(what + ": " + why); };
  if (bytes.size() < kHeaderBytes + kFooterBytes) {
    return corrupt(std::to_string(bytes.size()) + " bytes; a compact interval tree needs at least " +
                   std::to_string(kHeaderBytes + kFooterBytes));
  }
  if (std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) return corrupt("not a compact interval tree (bad magic)");
  const std::string_view body = bytes.substr(0, bytes.size() - kFooterBytes);
  if (!ChecksumMatches(LoadLE<uint64_t>(bytes.data() + body.size()), body.data(), body.size())) {
    return corrupt("compact interval tree checksum mismatch");
  }
  Reader in(body.substr(sizeof(kMagic)));
  uint8_t version, type_byte;
  uint16_t reserved;
  uint32_t node_count, entry_count;
  uint64_t distinct_intervals, distinct_endpoints;
  if (!(in.Read(&version) && in.Read(&type_byte) && in.Read(&reserved) && in.Read(&node_count) &&
        in.Read(&entry_count) && in.Read(&distinct_intervals) && in.Read(&distinct_endpoints))) {
    return corrupt("compact interval tree header truncated");
  }
  if (version != 1 && version != kVersion) {
    return corrupt("compact interval tree version " + std::to_string(version) + "; expected 1 or 2");
  }
  uint32_t records_per_chunk = 0;
  if (version >= 2 && !in.Read(&records_per_chunk)) return corrupt("compact interval tree header truncated");
  if (type_byte != static_cast<uint8_t>(type)) {
    return Status::InvalidArgument(what + ": compact interval tree of sample type code " + std::to_string(type_byte) +
                                   "; expected " + std::string(ScalarTypeName(type)));
  }
  const size_t t = ScalarSize(type);
  if (reserved != 0 || node_count > in.remaining() / NodeBytes(t) || entry_count > in.remaining() / EntryBytes(t)) {
    return corrupt("compact interval tree header inconsistent with its size");
  }
  CompactIntervalTree tree;
  tree.type_ = type;
  tree.nodes_.reserve(node_count);
  tree.entries_.reserve(entry_count);
  tree.records_per_chunk_ = records_per_chunk;
  VOXSTORE_RETURN_IF_ERROR(VisitScalarType(type, [&]<typename T>() {
    VOXSTORE_RETURN_IF_ERROR(
        ParseNodes<T>(&in, node_count, entry_count, &tree.nodes_, &tree.entries_, &tree.records_, what));
    return ParseSummary<T>(&in, records_per_chunk, &tree.entries_, &tree.boundary_vmins_, what);
  }));
  if (in.remaining() != 0) return corrupt("compact interval tree has trailing bytes");
  // Each brick holds >= 1 distinct (vmin, vmax) pair, no pair is in two bricks, and the split values
  // are distinct endpoints.
  if (distinct_intervals < entry_count || distinct_intervals > tree.records_ || distinct_endpoints < node_count ||
      distinct_endpoints > 2 * distinct_intervals) {
    return corrupt("compact interval tree header counts N/n inconsistent with its bricks");
  }
  tree.distinct_intervals_ = distinct_intervals;
  tree.distinct_endpoints_ = distinct_endpoints;
  return tree;
}

}  // namespace voxstore::index
