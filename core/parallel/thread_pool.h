// The engine's worker threads.
//
// parallel_for splits [0, n) into at most num_threads() contiguous chunks of
// nearly equal size and runs them concurrently; the split depends only on n
// and the thread count, so results are deterministic for a given thread count
// as long as each chunk writes its own outputs. Calls nested inside a chunk
// run serially on the calling thread.
#pragma once

#include <cstdint>
#include <functional>

namespace motion {

// Number of threads used by parallel_for (default: hardware concurrency, or
// the MOTION_THREADS environment variable).
int num_threads();
// Sets the thread count (>= 1); takes effect for the next parallel_for.
void set_num_threads(int threads);

// Calls body(begin, end) over disjoint chunks covering [0, n). A chunk is
// never smaller than min_chunk items (except the last), so small loops stay
// on one thread. Exceptions in a chunk are rethrown in the caller.
void parallel_for(int64_t n, int64_t min_chunk, const std::function<void(int64_t begin, int64_t end)>& body);

// Elementwise loops give each thread at least this many elements: handing a
// chunk to a worker costs a few microseconds (tens when it has gone to
// sleep), about what 32k values take to stream.
inline constexpr int64_t kMinElementsPerChunk = 32768;

// parallel_for over n elements (or rows of `row_size` elements each), in
// chunks of at least kMinElementsPerChunk elements.
inline void parallel_for_elements(int64_t n, const std::function<void(int64_t begin, int64_t end)>& body,
                                  int64_t row_size = 1) {
  parallel_for(n, (kMinElementsPerChunk + row_size - 1) / (row_size < 1 ? 1 : row_size), body);
}

// While one is alive, parallel_for calls made on this thread run serially on
// it, as if nested inside a chunk. For servers, which parallelise across
// requests (one request per thread) rather than within one: the workers run
// one batch at a time, so concurrent requests sharing them would queue behind
// each other's every op. Nests; other threads are unaffected.
class SerialRegion {
 public:
  SerialRegion();
  ~SerialRegion();
  SerialRegion(const SerialRegion&) = delete;
  SerialRegion& operator=(const SerialRegion&) = delete;

 private:
  bool previous_;
};

}  // namespace motion
