// RendererCache: the server's warm Renderers, one per (store, time step), least recently used
// first out. Each Renderer keeps up to `renderer_budget` bytes of blocks cached; at most
// memory_budget / renderer_budget of them are kept (at least one), so the server's block caches
// stay within the memory budget. An evicted Renderer lives on until its last frame ends.
// Thread safety: Get may be called from any thread.
#pragma once

#include <cstddef>
#include <cstdint>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <utility>

#include "voxstore/render.h"
#include "voxstore/store.h"

namespace voxstore::tools::serve {

class RendererCache {
 public:
  RendererCache(size_t renderer_budget, uint64_t memory_budget);

  // The Renderer of `store`'s step `timestep`, opened on first use (`name` keys it).
  Result<std::shared_ptr<Renderer>> Get(const std::string& name, const Store& store, int64_t timestep);

  size_t capacity() const { return capacity_; }
  size_t size() const;
  uint64_t evictions() const;

 private:
  struct Entry {
    std::string name;
    int64_t timestep;
    std::shared_ptr<Renderer> renderer;
  };
  const size_t renderer_budget_;
  const size_t capacity_;
  mutable std::mutex mutex_;
  std::list<Entry> entries_;  // most recently used first
  uint64_t evictions_ = 0;
};

}  // namespace voxstore::tools::serve
