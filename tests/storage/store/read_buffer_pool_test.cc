// ReadBufferPool: buffers of at least the asked size, aligned for direct I/O, reused only once
// released, the free list capped, and buffers valid after the pool's other holders let go.
#include "storage/store/read_buffer_pool.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>

namespace voxstore {
namespace {

TEST(ReadBufferPoolTest, BuffersAreBigEnoughAlignedAndReusedOnlyOnceReleased) {
  auto pool = ReadBufferPool::Create(size_t{8} << 20);
  auto a = pool->Take(100000);
  ASSERT_GE(a->size(), 100000u);
  EXPECT_EQ(reinterpret_cast<uintptr_t>(a->data()) % kDirectIoAlignment, 0u);
  auto b = pool->Take(100000);
  EXPECT_NE(a->data(), b->data());  // `a` is still held
  const char* a_data = a->data();
  a.reset();
  EXPECT_EQ(pool->free_bytes(), 131072u);  // its size class
  auto c = pool->Take(70000);              // the same class
  EXPECT_EQ(c->data(), a_data);
  EXPECT_EQ(pool->free_bytes(), 0u);
  auto small = pool->Take(10);
  EXPECT_EQ(small->size(), 65536u);  // the smallest class, not a freed larger one
}

TEST(ReadBufferPoolTest, ReleasedBuffersBeyondTheCapAreFreed) {
  auto pool = ReadBufferPool::Create(size_t{1} << 20);
  auto a = pool->Take(size_t{1} << 20);
  auto b = pool->Take(size_t{1} << 20);
  a.reset();
  b.reset();
  EXPECT_EQ(pool->free_bytes(), size_t{1} << 20);
}

TEST(ReadBufferPoolTest, ABufferOutlivesThePoolsOtherHolders) {
  auto pool = ReadBufferPool::Create(size_t{1} << 20);
  auto buffer = pool->Take(5000);
  pool.reset();
  std::memset(buffer->data(), 7, buffer->size());
  EXPECT_EQ(buffer->data()[4999], 7);
  buffer.reset();  // releases into the pool it kept alive, then frees both
}

}  // namespace
}  // namespace voxstore
