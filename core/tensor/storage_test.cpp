#include "core/tensor/storage.h"

#include <gtest/gtest.h>

#include <malloc.h>
#include <cstdlib>
#include <thread>

namespace motion {
namespace {

bool cache_disabled() {
  const char* off = std::getenv("MOTION_NO_BUFFER_CACHE");
  return off != nullptr && off[0] == '1';
}

TEST(StorageCacheTest, FreedBuffersAreReusedUpToTheLimit) {
  if (cache_disabled()) GTEST_SKIP() << "MOTION_NO_BUFFER_CACHE=1";
  storage_cache_clear();
  storage_cache_set_limit(std::size_t{1} << 30);
  float* first = nullptr;
  {
    auto a = allocate_storage<float>(1000);
    first = a.get();
  }
  EXPECT_EQ(storage_cache_bytes(), 4000u);
  {
    auto b = allocate_storage<float>(1000);  // the same size: the cached buffer
    EXPECT_EQ(b.get(), first);
    EXPECT_EQ(storage_cache_bytes(), 0u);
  }

  // A lower limit frees the excess now and keeps later frees under it.
  { auto c = allocate_storage<float>(3000), d = allocate_storage<float>(5000); }
  EXPECT_EQ(storage_cache_bytes(), 4000u + 12000u + 20000u);
  storage_cache_set_limit(20000);
  EXPECT_LE(storage_cache_bytes(), 20000u);
  storage_cache_clear();
  { auto e = allocate_storage<float>(4000), f = allocate_storage<float>(4000); }
  EXPECT_EQ(storage_cache_bytes(), 16000u);  // the second would exceed 20000
  storage_cache_set_limit(0);
  EXPECT_EQ(storage_cache_bytes(), 0u);
  { auto g = allocate_storage<float>(10); }
  EXPECT_EQ(storage_cache_bytes(), 0u);
  storage_cache_set_limit(std::size_t{1} << 30);
}

// A small buffer freed on a thread stays with that thread (counted in the
// cache) and is freed when the thread exits.
TEST(StorageCacheTest, AThreadsOwnBuffersGoWhenItExits) {
  if (cache_disabled()) GTEST_SKIP() << "MOTION_NO_BUFFER_CACHE=1";
  storage_cache_clear();
  storage_cache_set_limit(std::size_t{1} << 30);
  std::size_t while_alive = 0;
  std::thread worker([&while_alive] {
    { auto small = allocate_storage<float>(100); }
    while_alive = storage_cache_bytes();
  });
  worker.join();
  EXPECT_EQ(while_alive, 400u);
  EXPECT_EQ(storage_cache_bytes(), 0u);
}

// An 8 MiB block comes from the heap, not a fresh mapping, and its memory stays in the heap once freed.
TEST(StorageMallocTest, FreedBlocksStayInTheHeap) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer replaces malloc";
#else
  keep_freed_memory_in_the_heap();
  constexpr std::size_t kBytes = std::size_t{8} << 20;
  const std::size_t mapped_before = mallinfo2().hblkhd;
  void* block = std::malloc(kBytes);
  ASSERT_NE(block, nullptr);
  static_cast<volatile char*>(block)[kBytes - 1] = 1;
  EXPECT_EQ(mallinfo2().hblkhd, mapped_before);  // not mmap'ed
  std::free(block);
  EXPECT_GE(mallinfo2().fordblks, kBytes);  // kept, free, in the heap
#endif
}

}  // namespace
}  // namespace motion
