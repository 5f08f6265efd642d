#include "render/tile_schedule.h"

#include <algorithm>

namespace voxstore::render {
namespace {

uint64_t Morton2(uint32_t x, uint32_t y) {
  uint64_t code = 0;
  for (int bit = 0; bit < 32; ++bit) {
    code |= (uint64_t{(x >> bit) & 1u} << (2 * bit)) | (uint64_t{(y >> bit) & 1u} << (2 * bit + 1));
  }
  return code;
}

}  // namespace

std::vector<Tile> ZOrderTiles(int width, int height) {
  const int tx = (width + kTileSize - 1) / kTileSize, ty = (height + kTileSize - 1) / kTileSize;
  std::vector<std::pair<uint64_t, Tile>> keyed;
  keyed.reserve(static_cast<size_t>(tx) * ty);
  for (int y = 0; y < ty; ++y)
    for (int x = 0; x < tx; ++x) keyed.push_back({Morton2(x, y), Tile{x * kTileSize, y * kTileSize}});
  std::sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Tile> tiles;
  tiles.reserve(keyed.size());
  for (const auto& k : keyed) tiles.push_back(k.second);
  return tiles;
}

std::vector<TileGroup> GroupTilesByWeight(const std::vector<int64_t>& weights, int threads) {
  const int n = static_cast<int>(weights.size());
  int64_t total = 0;
  for (int64_t w : weights) total += w;
  std::vector<TileGroup> groups;
  int pos = 0;
  int64_t done = 0;  // weight of the tiles grouped so far
  double chunk = total / 2.0;
  // Each round gives p groups of chunk/p weight; rounds stop once a group would weigh under one list.
  while (pos < n && chunk / threads >= 1) {
    const int64_t round_start = done;
    for (int g = 1; g <= threads && pos < n; ++g) {
      const double target = static_cast<double>(round_start) + chunk * g / threads;
      const int first = pos;
      int64_t acc = done;
      while (pos < n && (pos == first || static_cast<double>(acc + weights[pos]) <= target)) acc += weights[pos++];
      groups.push_back({first, pos});
      done = acc;
    }
    chunk = static_cast<double>(total - done) / 2.0;
  }
  // The rest: one tile per group while it has weight; trailing empty tiles together.
  while (pos < n) {
    const int first = pos++;
    if (weights[first] == 0) {
      while (pos < n && weights[pos] == 0) ++pos;
    }
    groups.push_back({first, pos});
  }
  return groups;
}

}  // namespace voxstore::render
