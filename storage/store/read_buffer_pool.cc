#include "storage/store/read_buffer_pool.h"

#include <algorithm>
#include <bit>

namespace voxstore {
namespace {

constexpr size_t kSmallestClass = 64 << 10;

size_t SizeClass(size_t bytes) { return std::bit_ceil(std::max(bytes, kSmallestClass)); }

}  // namespace

std::shared_ptr<ReadBufferPool> ReadBufferPool::Create(size_t max_free_bytes) {
  return std::shared_ptr<ReadBufferPool>(new ReadBufferPool(max_free_bytes));
}

std::shared_ptr<AlignedBuffer> ReadBufferPool::Take(size_t bytes) {
  const size_t size = SizeClass(bytes);
  AlignedBuffer* buffer = nullptr;
  {
    std::lock_guard<std::mutex> lock(mu_);
    auto it = free_.find(size);
    if (it != free_.end() && !it->second.empty()) {
      buffer = new AlignedBuffer(std::move(it->second.back()));
      it->second.pop_back();
      free_bytes_ -= size;
    }
  }
  if (buffer == nullptr) buffer = new AlignedBuffer(size);
  return std::shared_ptr<AlignedBuffer>(buffer,
                                        [pool = shared_from_this()](AlignedBuffer* b) { pool->Release(b); });
}

void ReadBufferPool::Release(AlignedBuffer* buffer) {
  std::unique_ptr<AlignedBuffer> owned(buffer);
  std::lock_guard<std::mutex> lock(mu_);
  if (free_bytes_ + owned->size() > max_free_bytes_) return;
  free_bytes_ += owned->size();
  free_[owned->size()].push_back(std::move(*owned));
}

size_t ReadBufferPool::free_bytes() const {
  std::lock_guard<std::mutex> lock(mu_);
  return free_bytes_;
}

}  // namespace voxstore
