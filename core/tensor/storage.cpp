#include "core/tensor/storage.h"

#include <malloc.h>
#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <iterator>
#include <mutex>
#include <new>
#include <unordered_map>
#include <vector>

namespace motion {
namespace {

constexpr std::size_t kAlignment = 64;
constexpr std::size_t kDefaultCacheLimitBytes = std::size_t{1} << 30;  // 1 GiB
// Each thread keeps up to this many freed buffers of at most this size for itself.
constexpr int kThreadBufferCount = 32;
constexpr std::size_t kThreadBufferMaxBytes = 16 << 10;

std::size_t round_up(std::size_t bytes) {
  const std::size_t n = bytes == 0 ? kAlignment : bytes;
  return (n + kAlignment - 1) / kAlignment * kAlignment;
}

bool cache_enabled() {
  static const bool enabled = [] {
    const char* off = std::getenv("MOTION_NO_BUFFER_CACHE");
    return !(off != nullptr && off[0] == '1');
  }();
  return enabled;
}

// Bytes held by the shared cache and every thread's pool, and their cap.
std::atomic<std::size_t> cached_bytes{0};
std::atomic<std::size_t> limit_bytes{kDefaultCacheLimitBytes};

// Reserves `bytes` of the cap for a buffer to keep; false when it would go over.
bool reserve(std::size_t bytes) {
  std::size_t held = cached_bytes.load(std::memory_order_relaxed);
  do {
    if (held + bytes > limit_bytes.load(std::memory_order_relaxed)) return false;
  } while (!cached_bytes.compare_exchange_weak(held, held + bytes, std::memory_order_relaxed));
  return true;
}

// Small buffers a thread freed, kept for that thread's next tensors of the
// same size without a lock: a batch-1 forward pass allocates and frees its
// few small tensors over and over.
class ThreadBuffers {
 public:
  ~ThreadBuffers() { clear(); }

  void* take(std::size_t bytes) {
    for (int i = count_; i-- > 0;) {
      if (entries_[i].bytes != bytes) continue;
      void* p = entries_[i].data;
      entries_[i] = entries_[--count_];
      cached_bytes.fetch_sub(bytes, std::memory_order_relaxed);
      return p;
    }
    return nullptr;
  }

  bool keep(void* p, std::size_t bytes) {
    if (bytes > kThreadBufferMaxBytes || count_ == kThreadBufferCount || !reserve(bytes)) return false;
    entries_[count_++] = {p, bytes};
    return true;
  }

  // Frees buffers, most recently kept last, until the whole cache is within `limit`.
  void trim_to(std::size_t limit) {
    while (count_ > 0 && cached_bytes.load(std::memory_order_relaxed) > limit) {
      const Entry e = entries_[--count_];
      std::free(e.data);
      cached_bytes.fetch_sub(e.bytes, std::memory_order_relaxed);
    }
  }

  void clear() { trim_to(0); }

 private:
  struct Entry {
    void* data;
    std::size_t bytes;
  };
  Entry entries_[kThreadBufferCount] = {};
  int count_ = 0;
};

ThreadBuffers& thread_buffers() {
  thread_local ThreadBuffers buffers;
  return buffers;
}

// The cache shared by all threads, per buffer size, behind a lock.
class BufferCache {
 public:
  static BufferCache& instance() {
    static BufferCache* cache = new BufferCache();  // never destroyed: buffers may outlive statics
    return *cache;
  }

  void* take(std::size_t bytes) {
    if (cache_enabled()) {
      if (void* p = thread_buffers().take(bytes)) return p;
      std::lock_guard<std::mutex> lock(mutex_);
      auto it = free_.find(bytes);
      if (it != free_.end() && !it->second.empty()) {
        void* p = it->second.back();
        it->second.pop_back();
        cached_bytes.fetch_sub(bytes, std::memory_order_relaxed);
        return p;
      }
    }
    void* p = std::aligned_alloc(kAlignment, round_up(bytes));
    if (p == nullptr) throw std::bad_alloc();
    return p;
  }

  void give_back(void* p, std::size_t bytes) {
    if (cache_enabled()) {
      if (thread_buffers().keep(p, bytes)) return;
      std::lock_guard<std::mutex> lock(mutex_);
      if (reserve(bytes)) {
        free_[bytes].push_back(p);
        return;
      }
    }
    std::free(p);
  }

  // Lowers or raises the cap; buffers over a lower cap are freed at once
  // (the shared cache's first, then the calling thread's pool).
  void set_limit(std::size_t bytes) {
    limit_bytes.store(bytes, std::memory_order_relaxed);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      free_while([&] { return cached_bytes.load(std::memory_order_relaxed) > bytes; });
    }
    thread_buffers().trim_to(bytes);
  }

  void clear() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      free_while([] { return true; });
    }
    thread_buffers().clear();
  }

 private:
  // Frees shared buffers while `more()` holds (the caller holds the lock).
  template <typename F>
  void free_while(F more) {
    for (auto it = free_.begin(); it != free_.end() && more();) {
      auto& list = it->second;
      while (!list.empty() && more()) {
        std::free(list.back());
        list.pop_back();
        cached_bytes.fetch_sub(it->first, std::memory_order_relaxed);
      }
      it = list.empty() ? free_.erase(it) : std::next(it);
    }
  }

  std::mutex mutex_;
  std::unordered_map<std::size_t, std::vector<void*>> free_;
};

}  // namespace

template <typename T>
std::shared_ptr<T[]> allocate_storage(int64_t count) {
  const std::size_t bytes = static_cast<std::size_t>(count) * sizeof(T);
  T* p = static_cast<T*>(BufferCache::instance().take(bytes));
  return std::shared_ptr<T[]>(p, [bytes](T* q) { BufferCache::instance().give_back(q, bytes); });
}

void keep_freed_memory_in_the_heap() {
  constexpr int kMmapThreshold = 32 << 20;   // blocks below 32 MiB come from the heap
  constexpr int kTrimThreshold = 256 << 20;  // the heap keeps up to 256 MiB free at its top
  mallopt(M_MMAP_THRESHOLD, kMmapThreshold);
  mallopt(M_TRIM_THRESHOLD, kTrimThreshold);
}

void return_freed_memory_to_the_system() {
  constexpr int kGlibcDefault = 128 << 10;  // M_MMAP_THRESHOLD's and M_TRIM_THRESHOLD's defaults
  mallopt(M_MMAP_THRESHOLD, kGlibcDefault);
  mallopt(M_TRIM_THRESHOLD, kGlibcDefault);
  BufferCache::instance().clear();
  malloc_trim(0);
}

std::size_t storage_cache_bytes() { return cached_bytes.load(std::memory_order_relaxed); }
void storage_cache_clear() { BufferCache::instance().clear(); }
void storage_cache_set_limit(std::size_t bytes) { BufferCache::instance().set_limit(bytes); }

template std::shared_ptr<float[]> allocate_storage<float>(int64_t);
template std::shared_ptr<double[]> allocate_storage<double>(int64_t);
template std::shared_ptr<int64_t[]> allocate_storage<int64_t>(int64_t);

}  // namespace motion
