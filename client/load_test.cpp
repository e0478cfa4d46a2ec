#include "client/load_test.h"

#include <algorithm>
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

LoadTestResult run_load_test(const LoadTestOptions& options, const std::function<LoadTestCall(int worker)>& make_call) {
  if (options.workers < 1) throw std::invalid_argument("workers: must be >= 1");
  if (!(options.duration_s > 0)) throw std::invalid_argument("duration: must be > 0 s");
  if (!(options.rate_per_s >= 0) || !std::isfinite(options.rate_per_s)) {
    throw std::invalid_argument("rate: must be 0 (closed loop) or a positive number of calls per second");
  }
  using Clock = std::chrono::steady_clock;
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
      const Clock::time_point end = start + std::chrono::nanoseconds(static_cast<int64_t>(options.duration_s * 1e9));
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
