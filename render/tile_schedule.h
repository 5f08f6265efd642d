// Phase II work distribution (dissertation §5.4.2–5.4.3): the screen is cut into 8 × 8 pixel
// tiles ordered along a Z-order curve; each tile weighs the number of non-empty lists in it; the
// first half of the total weight W is split into p contiguous groups of equal weight, the next
// W/4 into p groups, and so on, so jobs shrink towards the end of the list. Threads then grab
// groups in order (dynamic hand-out).
// Plain functions and values; thread-safe.
#pragma once

#include <cstdint>
#include <vector>

namespace voxstore::render {

inline constexpr int kTileSize = 8;

struct Tile {
  int x0, y0;  // first pixel; the tile is clipped to the image
};

// Tiles of a width × height screen in Z-order (Morton order of the tile coordinates).
std::vector<Tile> ZOrderTiles(int width, int height);

// Contiguous groups [first, last) of `weights.size()` tiles, by the halving rule above, for
// `threads` threads. Every tile belongs to exactly one group; groups follow the tile order.
struct TileGroup {
  int first, last;
};
std::vector<TileGroup> GroupTilesByWeight(const std::vector<int64_t>& weights, int threads);

}  // namespace voxstore::render
