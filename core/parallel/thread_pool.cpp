#include "core/parallel/thread_pool.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

namespace motion {
namespace {

thread_local bool inside_parallel_region = false;

int default_threads() {
  if (const char* env = std::getenv("MOTION_THREADS")) {
    const int n = std::atoi(env);
    if (n >= 1) return n;
  }
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

// A fixed set of workers that run one batch of tasks at a time.
class WorkerPool {
 public:
  static WorkerPool& instance() {
    static WorkerPool* pool = new WorkerPool();  // leaked on purpose: workers may run during static destruction
    return *pool;
  }

  int threads() {
    std::lock_guard<std::mutex> lock(config_mutex_);
    return threads_;
  }

  void set_threads(int threads) {
    if (threads < 1) throw std::invalid_argument("thread count must be >= 1, got " + std::to_string(threads));
    std::lock_guard<std::mutex> lock(config_mutex_);
    threads_ = threads;
  }

  // Runs tasks [0, count) with task 0 on the caller; blocks until all finish.
  void run(int count, const std::function<void(int)>& task) {
    std::lock_guard<std::mutex> run_lock(run_mutex_);  // one batch at a time
    ensure_workers(count - 1);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      task_ = &task;
      pending_ = count - 1;
      next_task_ = 1;
      task_count_ = count;
      error_ = nullptr;
      ++generation_;
    }
    wake_.notify_all();
    run_one(task, 0);
    spin_while([&] { return pending_.load(std::memory_order_acquire) != 0; });
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [&] { return pending_ == 0; });
    task_ = nullptr;
    if (error_) std::rethrow_exception(error_);
  }

 private:
  WorkerPool() : threads_(default_threads()) {}

  void ensure_workers(int needed) {
    while (static_cast<int>(workers_.size()) < needed) {
      workers_.emplace_back([this] { worker_loop(); });
      workers_.back().detach();
    }
  }

  void run_one(const std::function<void(int)>& task, int index) {
    inside_parallel_region = true;
    try {
      task(index);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!error_) error_ = std::current_exception();
    }
    inside_parallel_region = false;
  }

  // Waits up to kSpin for `busy()` to turn false without sleeping: a worker
  // woken from a condition variable takes tens of microseconds on this kind
  // of machine, longer than many of the ops that split over the threads.
  template <typename F>
  static void spin_while(F busy) {
    const auto until = std::chrono::steady_clock::now() + kSpin;
    for (int i = 0; busy(); ++i) {
      if ((i & 63) == 63 && std::chrono::steady_clock::now() > until) return;
#if defined(__x86_64__)
      __builtin_ia32_pause();
#endif
    }
  }

  void worker_loop() {
    uint64_t seen = 0;
    for (;;) {
      spin_while([&] { return generation_.load(std::memory_order_acquire) == seen; });
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return generation_ != seen && task_ != nullptr && next_task_ < task_count_; });
      seen = generation_;
      while (task_ != nullptr && next_task_ < task_count_) {
        const int index = next_task_++;
        const auto* task = task_;
        lock.unlock();
        run_one(*task, index);
        lock.lock();
        if (--pending_ == 0) done_.notify_all();
      }
    }
  }

  static constexpr std::chrono::microseconds kSpin{100};

  std::mutex config_mutex_;
  int threads_;

  std::mutex run_mutex_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  std::vector<std::thread> workers_;
  const std::function<void(int)>* task_ = nullptr;
  std::atomic<int> pending_ = 0;  // atomics, read without the lock while spinning
  int next_task_ = 0;
  int task_count_ = 0;
  std::atomic<uint64_t> generation_ = 0;
  std::exception_ptr error_;
};

}  // namespace

int num_threads() { return WorkerPool::instance().threads(); }

SerialRegion::SerialRegion() : previous_(inside_parallel_region) { inside_parallel_region = true; }

SerialRegion::~SerialRegion() { inside_parallel_region = previous_; }
void set_num_threads(int threads) { WorkerPool::instance().set_threads(threads); }

void parallel_for(int64_t n, int64_t min_chunk, const std::function<void(int64_t, int64_t)>& body) {
  if (n <= 0) return;
  const int64_t max_chunks = std::max<int64_t>(1, n / std::max<int64_t>(1, min_chunk));
  const int64_t chunks = inside_parallel_region ? 1 : std::min<int64_t>(num_threads(), max_chunks);
  if (chunks <= 1) {
    body(0, n);
    return;
  }
  const auto chunk_range = [n, chunks](int64_t c) {
    const int64_t base = n / chunks;
    const int64_t extra = n % chunks;
    const int64_t begin = c * base + std::min(c, extra);
    return std::pair<int64_t, int64_t>(begin, begin + base + (c < extra ? 1 : 0));
  };
  WorkerPool::instance().run(static_cast<int>(chunks), [&](int c) {
    const auto [begin, end] = chunk_range(c);
    body(begin, end);
  });
}

}  // namespace motion
