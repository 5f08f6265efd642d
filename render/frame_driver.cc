#include "render/frame_driver.h"

namespace voxstore::render {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

HybridSchedule PlanHybridFrame(const FrameSpec& spec) {
  HybridSchedule plan{BlockLists(spec.width, spec.height, spec.k), {}, {}, {}, {}};
  plan.phase1 = spec.generate_lists(&plan.lists);
  plan.tiles = ZOrderTiles(spec.width, spec.height);
  plan.weights.assign(plan.tiles.size(), 0);
  for (size_t n = 0; n < plan.tiles.size(); ++n) plan.weights[n] = TileWeight(plan.lists, plan.tiles[n], spec.weight_rule);
  plan.groups = GroupTilesByWeight(plan.weights, spec.threads);
  if (!spec.prefetch.empty()) {
    const std::vector<uint32_t> order = ListedBlocksInOrder(plan.lists, plan.tiles, spec.total_blocks);
    for (BlockCache* cache : spec.prefetch) cache->Prefetch(order);
  }
  return plan;
}

}  // namespace voxstore::render
