#include "tools/serve/renderer_cache.h"

#include <algorithm>

namespace voxstore::tools::serve {

RendererCache::RendererCache(size_t renderer_budget, uint64_t memory_budget)
    : renderer_budget_(renderer_budget),
      capacity_(static_cast<size_t>(std::max<uint64_t>(1, memory_budget / std::max<size_t>(1, renderer_budget)))) {}

Result<std::shared_ptr<Renderer>> RendererCache::Get(const std::string& name, const Store& store, int64_t timestep) {
  {
    std::lock_guard lock(mutex_);
    for (auto it = entries_.begin(); it != entries_.end(); ++it) {
      if (it->name == name && it->timestep == timestep) {
        entries_.splice(entries_.begin(), entries_, it);
        return it->renderer;
      }
    }
  }
  // Opening reads the catalog: outside the lock. Two requests racing here open two; one is kept.
  VOXSTORE_ASSIGN_OR_RETURN(std::shared_ptr<const Step> step, store.OpenStep(timestep));
  VOXSTORE_ASSIGN_OR_RETURN(std::unique_ptr<Renderer> opened, Renderer::Open(step, {.memory_budget = renderer_budget_}));
  std::shared_ptr<Renderer> renderer = std::move(opened);
  std::lock_guard lock(mutex_);
  for (const Entry& e : entries_) {
    if (e.name == name && e.timestep == timestep) return e.renderer;
  }
  entries_.push_front({name, timestep, renderer});
  while (entries_.size() > capacity_) {
    entries_.pop_back();
    ++evictions_;
  }
  return renderer;
}

size_t RendererCache::size() const {
  std::lock_guard lock(mutex_);
  return entries_.size();
}

uint64_t RendererCache::evictions() const {
  std::lock_guard lock(mutex_);
  return evictions_;
}

}  // namespace voxstore::tools::serve
