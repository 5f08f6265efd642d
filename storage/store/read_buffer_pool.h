// ReadBufferPool: the aligned buffers brick reads land in, shared between a read pipeline and the
// record views it hands out (BrickFileReader::ReadRangeViews), so records reach their consumer
// without a copy and a buffer is reused (no fresh page faults) once its last holder lets go.
//
// Take() returns a buffer of at least the asked size, from a power-of-two size class (64 KiB and
// up), so a view of a small request never pins a large buffer. A released buffer goes back to the
// pool while its free buffers total at most `max_free_bytes`, and is freed otherwise.
// Ownership: Take() hands out shared ownership; each buffer holds the pool alive, so buffers may
// outlive the reader. Thread safety: Take() and releases may happen on any threads at once.
#pragma once

#include <cstddef>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include "storage/base/aligned_buffer.h"

namespace voxstore {

class ReadBufferPool : public std::enable_shared_from_this<ReadBufferPool> {
 public:
  static std::shared_ptr<ReadBufferPool> Create(size_t max_free_bytes);

  // A buffer of at least `bytes` bytes, aligned for direct I/O, contents unspecified.
  std::shared_ptr<AlignedBuffer> Take(size_t bytes);
  // Bytes held by free buffers (for tests).
  size_t free_bytes() const;

 private:
  explicit ReadBufferPool(size_t max_free_bytes) : max_free_bytes_(max_free_bytes) {}
  void Release(AlignedBuffer* buffer);

  const size_t max_free_bytes_;
  mutable std::mutex mu_;
  std::map<size_t, std::vector<AlignedBuffer>> free_;  // by size class
  size_t free_bytes_ = 0;
};

}  // namespace voxstore
