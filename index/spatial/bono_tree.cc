#include "index/spatial/bono_tree.h"

#include <algorithm>
#include <cassert>
#include <cstring>
#include <vector>

#include "storage/base/checksum.h"
#include "storage/base/endian.h"

namespace voxstore::index {
namespace {

constexpr char kMagic[8] = {'V', 'X', 'B', 'O', 'N', 'O', '0', '2'};
constexpr size_t kHeaderBytes = 48;  // magic, counts x/y/z (int64), node count (uint64), root level, type (uint32)

bool Inside(const std::array<int64_t, 3>& o, const Dims& g) { return o[0] < g.x && o[1] < g.y && o[2] < g.z; }

}  // namespace

BonoTree BonoTree::Build(Dims counts, std::span<const ValueRange> block_ranges) {
  assert(block_ranges.size() == static_cast<size_t>(counts.Voxels()) && !block_ranges.empty());
  BonoTree tree;
  tree.counts_ = counts;
  const int64_t longest = std::max({counts.x, counts.y, counts.z});
  while ((int64_t{1} << tree.root_level_) < longest) ++tree.root_level_;
  tree.nodes_.emplace_back();
  tree.BuildNode(block_ranges, 0, {0, 0, 0}, tree.root_level_);
  return tree;
}

// Fills the already allocated node `self` and appends its subtree.
void BonoTree::BuildNode(std::span<const ValueRange> ranges, uint32_t self, std::array<int64_t, 3> origin,
                         int level) {
  nodes_[self].level = static_cast<uint8_t>(level);
  if (level == 0) {
    const uint32_t id = static_cast<uint32_t>(origin[0] + counts_.x * (origin[1] + counts_.y * origin[2]));
    nodes_[self].first = id;
    nodes_[self].range = ranges[id];
    return;
  }
  uint8_t mask = 0;
  for (int c = 0; c < 8; ++c) {
    if (Inside(ChildOrigin(origin, level, c), counts_)) mask |= static_cast<uint8_t>(1u << c);
  }
  const uint32_t first = static_cast<uint32_t>(nodes_.size());
  nodes_[self].child_mask = mask;
  nodes_[self].first = first;
  nodes_.resize(nodes_.size() + static_cast<size_t>(__builtin_popcount(mask)));
  ValueRange range;
  uint32_t slot = first;
  for (int c = 0; c < 8; ++c) {
    if (!(mask & (1u << c))) continue;
    BuildNode(ranges, slot, ChildOrigin(origin, level, c), level - 1);
    range.Extend(nodes_[slot].range);
    ++slot;
  }
  nodes_[self].range = range;
}

size_t BonoTree::SerializedBytes(ScalarType type) const {
  return kHeaderBytes + nodes_.size() * 2 * ScalarSize(type) + 8;
}

std::string BonoTree::Serialize(ScalarType type) const {
  std::string out(SerializedBytes(type), '\0');
  char* p = out.data();
  std::memcpy(p, kMagic, 8);
  StoreLE<int64_t>(p + 8, counts_.x);
  StoreLE<int64_t>(p + 16, counts_.y);
  StoreLE<int64_t>(p + 24, counts_.z);
  StoreLE<uint64_t>(p + 32, nodes_.size());
  StoreLE<uint32_t>(p + 40, static_cast<uint32_t>(root_level_));
  StoreLE<uint32_t>(p + 44, static_cast<uint32_t>(type));
  p += kHeaderBytes;
  VisitScalarType(type, [&]<typename T>() {
    for (const Node& n : nodes_) {
      StoreRangeLE<T>(n.range, p);
      p += 2 * sizeof(T);
    }
  });
  StoreLE<uint64_t>(p, Checksum64(out.data(), out.size() - 8));
  return out;
}

Result<BonoTree> BonoTree::Parse(std::string_view bytes, const std::string& what) {
  if (bytes.size() < kHeaderBytes + 8 || std::memcmp(bytes.data(), kMagic, 8) != 0) {
    return Status::Corruption(what + ": not a BONO tree (bad magic or too short)");
  }
  const char* p = bytes.data();
  if (!ChecksumMatches(LoadLE<uint64_t>(p + bytes.size() - 8), p, bytes.size() - 8)) {
    return Status::Corruption(what + ": BONO tree checksum mismatch");
  }
  const Dims counts{LoadLE<int64_t>(p + 8), LoadLE<int64_t>(p + 16), LoadLE<int64_t>(p + 24)};
  const uint64_t count = LoadLE<uint64_t>(p + 32);
  const uint32_t root_level = LoadLE<uint32_t>(p + 40);
  const uint32_t type_code = LoadLE<uint32_t>(p + 44);
  const auto type = static_cast<ScalarType>(type_code);
  const bool type_ok = type_code >= static_cast<uint32_t>(ScalarType::kUint8) &&
                       type_code <= static_cast<uint32_t>(ScalarType::kFloat32);
  // Each count is bounded before the product, and count by the file size before it is scaled, so
  // that neither overflows (a fuzzed header did both).
  constexpr int64_t kMaxBlocks = int64_t{1} << 32;
  const bool counts_ok = counts.x > 0 && counts.y > 0 && counts.z > 0 && counts.x <= kMaxBlocks &&
                         counts.y <= kMaxBlocks / counts.x && counts.z <= kMaxBlocks / (counts.x * counts.y);
  if (!type_ok || !counts_ok || count > bytes.size() ||
      count < static_cast<uint64_t>(counts.Voxels()) ||  // a leaf per block: bounds Build's memory by the file's
      bytes.size() != kHeaderBytes + count * 2 * ScalarSize(type) + 8) {
    return Status::Corruption(what + ": BONO tree header does not match its " + std::to_string(bytes.size()) +
                              " bytes");
  }
  // The structure follows from the counts; the ranges are stored in node order.
  BonoTree tree = Build(counts, std::vector<ValueRange>(static_cast<size_t>(counts.Voxels())));
  if (tree.nodes_.size() != count || tree.root_level_ != static_cast<int>(root_level)) {
    return Status::Corruption(what + ": BONO tree of " + std::to_string(count) + " nodes, expected " +
                              std::to_string(tree.nodes_.size()) + " for its block grid");
  }
  p += kHeaderBytes;
  VisitScalarType(type, [&]<typename T>() {
    for (Node& n : tree.nodes_) {
      n.range = LoadRangeLE<T>(p);
      p += 2 * sizeof(T);
    }
  });
  return tree;
}

}  // namespace voxstore::index
