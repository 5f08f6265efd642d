#include "index/spatial/bono_tree.h"

#include <algorithm>
#include <cassert>
#include <cstring>

#include "storage/base/checksum.h"
#include "storage/base/endian.h"

namespace voxstore::index {
namespace {

constexpr char kMagic[8] = {'V', 'X', 'B', 'O', 'N', 'O', '0', '1'};
constexpr size_t kHeaderBytes = 48;  // magic, counts x/y/z (int64), node count (uint64), root level (uint64)
constexpr size_t kNodeBytes = 16;    // vmin, vmax (float32), first (uint32), child_mask, level, 2 zero bytes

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

size_t BonoTree::SerializedBytes() const { return kHeaderBytes + nodes_.size() * kNodeBytes + 8; }

std::string BonoTree::Serialize() const {
  std::string out(SerializedBytes(), '\0');
  char* p = out.data();
  std::memcpy(p, kMagic, 8);
  StoreLE<int64_t>(p + 8, counts_.x);
  StoreLE<int64_t>(p + 16, counts_.y);
  StoreLE<int64_t>(p + 24, counts_.z);
  StoreLE<uint64_t>(p + 32, nodes_.size());
  StoreLE<uint64_t>(p + 40, static_cast<uint64_t>(root_level_));
  p += kHeaderBytes;
  for (const Node& n : nodes_) {
    StoreLE<float>(p, n.range.vmin);
    StoreLE<float>(p + 4, n.range.vmax);
    StoreLE<uint32_t>(p + 8, n.first);
    p[12] = static_cast<char>(n.child_mask);
    p[13] = static_cast<char>(n.level);
    p += kNodeBytes;
  }
  StoreLE<uint64_t>(p, Checksum64(out.data(), out.size() - 8));
  return out;
}

Result<BonoTree> BonoTree::Parse(std::string_view bytes, const std::string& what) {
  if (bytes.size() < kHeaderBytes + 8 || std::memcmp(bytes.data(), kMagic, 8) != 0) {
    return Status::Corruption(what + ": not a BONO tree (bad magic or too short)");
  }
  const char* p = bytes.data();
  if (LoadLE<uint64_t>(p + bytes.size() - 8) != Checksum64(p, bytes.size() - 8)) {
    return Status::Corruption(what + ": BONO tree checksum mismatch");
  }
  BonoTree tree;
  tree.counts_ = {LoadLE<int64_t>(p + 8), LoadLE<int64_t>(p + 16), LoadLE<int64_t>(p + 24)};
  const uint64_t count = LoadLE<uint64_t>(p + 32);
  tree.root_level_ = static_cast<int>(LoadLE<uint64_t>(p + 40));
  if (count == 0 || bytes.size() != kHeaderBytes + count * kNodeBytes + 8 || tree.counts_.x <= 0 ||
      tree.counts_.y <= 0 || tree.counts_.z <= 0 || tree.root_level_ > 32) {
    return Status::Corruption(what + ": BONO tree header does not match its " + std::to_string(bytes.size()) +
                              " bytes");
  }
  tree.nodes_.resize(count);
  p += kHeaderBytes;
  for (uint64_t i = 0; i < count; ++i, p += kNodeBytes) {
    Node& n = tree.nodes_[i];
    n.range = {LoadLE<float>(p), LoadLE<float>(p + 4)};
    n.first = LoadLE<uint32_t>(p + 8);
    n.child_mask = static_cast<uint8_t>(p[12]);
    n.level = static_cast<uint8_t>(p[13]);
    const uint64_t children = static_cast<uint64_t>(__builtin_popcount(n.child_mask));
    const bool bad_link = n.leaf() ? n.first >= static_cast<uint64_t>(tree.counts_.Voxels())
                                   : (n.first <= i || n.first + children > count);
    if (bad_link || (n.leaf() != (n.level == 0))) {
      return Status::Corruption(what + ": BONO node " + std::to_string(i) + " is malformed");
    }
  }
  return tree;
}

}  // namespace voxstore::index
