#include "core/parallel/thread_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <set>
#include <thread>

namespace motion {
namespace {

struct Calls {
  std::mutex mutex;
  int chunks = 0;
  int64_t covered = 0;
  std::set<std::thread::id> threads;
};

void count_chunks(Calls& calls) {
  parallel_for(1000, 1, [&](int64_t begin, int64_t end) {
    std::lock_guard lock(calls.mutex);
    ++calls.chunks;
    calls.covered += end - begin;
    calls.threads.insert(std::this_thread::get_id());
  });
}

TEST(ThreadPoolTest, SplitsIntoOneChunkPerThread) {
  set_num_threads(2);
  Calls calls;
  count_chunks(calls);
  EXPECT_EQ(calls.chunks, 2);
  EXPECT_EQ(calls.covered, 1000);
}

// Elementwise loops split only where each chunk gets kMinElementsPerChunk
// elements: by elements, or by rows of row_size elements.
TEST(ThreadPoolTest, ElementLoopsSplitOnlyIntoChunksOfEnoughElements) {
  set_num_threads(2);
  const auto chunks_of = [](int64_t n, int64_t row_size) {
    std::mutex mutex;
    int chunks = 0;
    int64_t covered = 0;
    parallel_for_elements(
        n,
        [&](int64_t begin, int64_t end) {
          std::lock_guard lock(mutex);
          ++chunks;
          covered += end - begin;
        },
        row_size);
    EXPECT_EQ(covered, n);
    return chunks;
  };
  EXPECT_EQ(chunks_of(kMinElementsPerChunk * 2 - 1, 1), 1);
  EXPECT_EQ(chunks_of(kMinElementsPerChunk * 2, 1), 2);
  EXPECT_EQ(chunks_of(63, 1024), 1);  // 64 rows of 1,024 make two chunks of 32,768
  EXPECT_EQ(chunks_of(64, 1024), 2);
}

TEST(ThreadPoolTest, SerialRegionRunsOnTheCallingThreadAndNests) {
  set_num_threads(2);
  {
    const SerialRegion outer;
    {
      const SerialRegion inner;
      Calls calls;
      count_chunks(calls);
      EXPECT_EQ(calls.chunks, 1);
    }
    Calls calls;  // still inside the outer region
    count_chunks(calls);
    EXPECT_EQ(calls.chunks, 1);
    EXPECT_EQ(calls.covered, 1000);
    EXPECT_EQ(calls.threads, std::set<std::thread::id>{std::this_thread::get_id()});
  }
  Calls after;
  count_chunks(after);
  EXPECT_EQ(after.chunks, 2);
}

TEST(ThreadPoolTest, SerialRegionOnOneThreadLeavesOthersParallel) {
  set_num_threads(2);
  const SerialRegion serial;
  std::atomic<int> other_chunks{0};
  std::thread other([&] {
    Calls calls;
    count_chunks(calls);
    other_chunks = calls.chunks;
  });
  other.join();
  EXPECT_EQ(other_chunks.load(), 2);
}

}  // namespace
}  // namespace motion
