#include "client/load_test.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace motion::client {

int LoadTestResult::failed() const {
  int n = 0;
  for (const auto& [message, count] : errors) n += count;
  return n;
}

std::chrono::nanoseconds scheduled_send(int worker, int workers, int64_t index, double rate_per_s) {
  // Calls are numbered round-robin over the workers: call (index * workers + worker) of the whole schedule.
  const double call = static_cast<double>(index) * workers + worker;
  return std::chrono::nanoseconds(static_cast<int64_t>(std::llround(call * 1e9 / rate_per_s)));
}

double percentile(std::vector<double>& v, double p) {
  if (v.empty()) return 0;
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

namespace {

using Clock = std::chrono::steady_clock;

void check_options(const LoadTestOptions& options) {
  if (options.workers < 1) throw std::invalid_argument("workers: must be >= 1");
  if (!(options.duration_s > 0)) throw std::invalid_argument("duration: must be > 0 s");
  if (!(options.rate_per_s >= 0) || !std::isfinite(options.rate_per_s)) {
    throw std::invalid_argument("rate: must be 0 (closed loop) or a positive number of calls per second");
  }
}

Clock::duration duration_of(const LoadTestOptions& options) {
  return std::chrono::nanoseconds(static_cast<int64_t>(options.duration_s * 1e9));
}

// The workers of run_async_load_test: each sends its next call when its last has ended, until the end.
class AsyncLoop {
 public:
  AsyncLoop(const LoadTestOptions& options, const std::function<AsyncLoadTestCall(int worker)>& make_call)
      : workers_(static_cast<std::size_t>(options.workers)), running_(options.workers) {
    for (int w = 0; w < options.workers; ++w) workers_[static_cast<std::size_t>(w)].call = make_call(w);
    start_ = Clock::now();
    end_ = start_ + duration_of(options);
  }

  LoadTestResult run() {
    // The first calls of all workers, then again for those answered at once, round-robin.
    std::vector<Worker*> sending;
    for (Worker& w : workers_) sending.push_back(&w);
    while (!sending.empty()) {
      std::vector<Worker*> again;
      for (Worker* w : sending)
        if (send(*w)) again.push_back(w);
      sending = std::move(again);
    }
    std::unique_lock lock(mutex_);
    finished_.wait(lock, [this] { return running_ == 0; });
    result_.elapsed_s = std::chrono::duration<double>(Clock::now() - start_).count();
    return std::move(result_);
  }

 private:
  enum Phase { kSending, kSent, kAnsweredWhileSending };
  struct Worker {
    AsyncLoadTestCall call;
    Clock::time_point sent;
    std::atomic<int> phase{kSending};
    std::vector<double> latencies;
    std::map<std::string, int> errors;
  };

  // Sends w's next call, or retires w when the time is up; true when the call was answered before it returned
  // (the caller sends the next: a loop, not a recursion).
  bool send(Worker& w) {
    w.sent = Clock::now();
    if (w.sent >= end_) {
      retire(w);
      return false;
    }
    w.phase = kSending;
    w.call([this, &w](std::string error) { answered(w, error); });
    return w.phase.exchange(kSent) == kAnsweredWhileSending;
  }

  void answered(Worker& w, const std::string& error) {
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - w.sent).count();
    if (error.empty()) {
      w.latencies.push_back(ms);
    } else {
      ++w.errors[error];
    }
    if (w.phase.exchange(kAnsweredWhileSending) != kSent) return;  // its sender sends the next
    while (send(w)) {
    }
  }

  void retire(Worker& w) {
    std::lock_guard lock(mutex_);
    result_.latencies_ms.insert(result_.latencies_ms.end(), w.latencies.begin(), w.latencies.end());
    for (const auto& [k, v] : w.errors) result_.errors[k] += v;
    if (--running_ == 0) finished_.notify_all();
  }

  std::vector<Worker> workers_;
  Clock::time_point start_, end_;
  std::mutex mutex_;
  std::condition_variable finished_;
  int running_;
  LoadTestResult result_;
};

}  // namespace

LoadTestResult run_async_load_test(const LoadTestOptions& options,
                                   const std::function<AsyncLoadTestCall(int worker)>& make_call) {
  check_options(options);
  if (options.rate_per_s > 0) throw std::invalid_argument("rate: asynchronous calls run a closed loop only");
  return AsyncLoop(options, make_call).run();
}

LoadTestResult run_load_test(const LoadTestOptions& options, const std::function<LoadTestCall(int worker)>& make_call) {
  check_options(options);
  const bool open_loop = options.rate_per_s > 0;
  std::mutex mutex;
  LoadTestResult result;
  // Every worker builds its call (its connection) first; the clock starts when all are ready.
  int ready = 0;
  std::condition_variable all_ready;
  Clock::time_point start;
  std::vector<std::thread> pool;
  for (int w = 0; w < options.workers; ++w) {
    pool.emplace_back([&, w] {
      LoadTestCall call = make_call(w);
      {
        std::unique_lock lock(mutex);
        if (++ready == options.workers) {
          start = Clock::now();
          all_ready.notify_all();
        } else {
          all_ready.wait(lock, [&] { return ready == options.workers; });
        }
      }
      const Clock::time_point end = start + duration_of(options);
      std::vector<double> latencies;
      std::map<std::string, int> errors;
      int64_t behind = 0;
      for (int64_t i = 0;; ++i) {
        Clock::time_point t0 = Clock::now();
        if (open_loop) {
          const Clock::time_point due = start + scheduled_send(w, options.workers, i, options.rate_per_s);
          if (due >= end) break;
          if (due > t0) {
            // Ahead of schedule: wait, and time the call from when it is sent (the
            // worker's own wake-up delay is the client's, not the server's).
            std::this_thread::sleep_until(due);
            t0 = Clock::now();
          } else {
            // Behind (the last call overran its slot): the wait counts against the server.
            if (t0 - due > std::chrono::microseconds(100)) ++behind;
            t0 = due;
          }
        } else if (t0 >= end) {
          break;
        }
        const std::string error = call();
        const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
        if (error.empty()) {
          latencies.push_back(ms);
        } else {
          ++errors[error];
        }
      }
      std::lock_guard lock(mutex);
      result.latencies_ms.insert(result.latencies_ms.end(), latencies.begin(), latencies.end());
      for (const auto& [k, v] : errors) result.errors[k] += v;
      result.behind_schedule += behind;
    });
  }
  for (auto& t : pool) t.join();
  result.elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

}  // namespace motion::client
