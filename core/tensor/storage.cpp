#include "core/tensor/storage.h"

#include <malloc.h>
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

class BufferCache {
 public:
  static BufferCache& instance() {
    static BufferCache* cache = new BufferCache();  // never destroyed: buffers may outlive statics
    return *cache;
  }

  void* take(std::size_t bytes) {
    if (enabled_) {
      std::lock_guard<std::mutex> lock(mutex_);
      auto it = free_.find(bytes);
      if (it != free_.end() && !it->second.empty()) {
        void* p = it->second.back();
        it->second.pop_back();
        cached_bytes_ -= bytes;
        return p;
      }
    }
    void* p = std::aligned_alloc(kAlignment, round_up(bytes));
    if (p == nullptr) throw std::bad_alloc();
    return p;
  }

  void give_back(void* p, std::size_t bytes) {
    if (enabled_) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (cached_bytes_ + bytes <= limit_bytes_) {
        free_[bytes].push_back(p);
        cached_bytes_ += bytes;
        return;
      }
    }
    std::free(p);
  }

  std::size_t cached_bytes() {
    std::lock_guard<std::mutex> lock(mutex_);
    return cached_bytes_;
  }

  // Lowers or raises the cap; buffers over a lower cap are freed at once.
  void set_limit(std::size_t bytes) {
    std::lock_guard<std::mutex> lock(mutex_);
    limit_bytes_ = bytes;
    for (auto it = free_.begin(); it != free_.end() && cached_bytes_ > limit_bytes_;) {
      auto& list = it->second;
      while (!list.empty() && cached_bytes_ > limit_bytes_) {
        std::free(list.back());
        list.pop_back();
        cached_bytes_ -= it->first;
      }
      it = list.empty() ? free_.erase(it) : std::next(it);
    }
  }

  void clear() {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& [bytes, list] : free_) {
      for (void* p : list) std::free(p);
    }
    free_.clear();
    cached_bytes_ = 0;
  }

 private:
  BufferCache() {
    const char* off = std::getenv("MOTION_NO_BUFFER_CACHE");
    enabled_ = !(off != nullptr && off[0] == '1');
  }
  static std::size_t round_up(std::size_t bytes) {
    std::size_t n = bytes == 0 ? kAlignment : bytes;
    return (n + kAlignment - 1) / kAlignment * kAlignment;
  }

  bool enabled_ = true;
  std::mutex mutex_;
  std::unordered_map<std::size_t, std::vector<void*>> free_;
  std::size_t cached_bytes_ = 0;
  std::size_t limit_bytes_ = kDefaultCacheLimitBytes;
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

std::size_t storage_cache_bytes() { return BufferCache::instance().cached_bytes(); }
void storage_cache_clear() { BufferCache::instance().clear(); }
void storage_cache_set_limit(std::size_t bytes) { BufferCache::instance().set_limit(bytes); }

template std::shared_ptr<float[]> allocate_storage<float>(int64_t);
template std::shared_ptr<double[]> allocate_storage<double>(int64_t);
template std::shared_ptr<int64_t[]> allocate_storage<int64_t>(int64_t);

}  // namespace motion
