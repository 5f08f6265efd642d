// AlignedBuffer: heap memory aligned for direct I/O, and the rounding helpers that go with it.
// The one place voxstore rounds offsets and lengths to an alignment (STYLE.md, practice 4).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>

namespace voxstore {

inline uint64_t AlignDown(uint64_t v, uint64_t a) { return v / a * a; }
inline uint64_t AlignUp(uint64_t v, uint64_t a) { return (v + a - 1) / a * a; }

// kDirectIoAlignment is enough for O_DIRECT on every Linux file system voxstore targets.
inline constexpr size_t kDirectIoAlignment = 4096;

class AlignedBuffer {
 public:
  AlignedBuffer() = default;
  // Allocates at least `size` bytes (rounded up to `alignment`), uninitialised.
  explicit AlignedBuffer(size_t size, size_t alignment = kDirectIoAlignment)
      : size_(AlignUp(size, alignment)),
        data_(static_cast<char*>(std::aligned_alloc(alignment, size_ ? size_ : alignment))) {}
  char* data() { return data_.get(); }
  const char* data() const { return data_.get(); }
  size_t size() const { return size_; }

 private:
  struct Free { void operator()(char* p) const { std::free(p); } };
  size_t size_ = 0;
  std::unique_ptr<char, Free> data_;
};

}  // namespace voxstore
