#pragma once
// The load generator behind `motionctl bench`, free of gRPC: N workers each
// call a function for a duration and time it.
//
// Two arrival models:
// - closed loop (rate 0): each worker sends its next call as soon as the last
//   one returns, so N calls are always in flight and the throughput is what
//   the server sustains; by Little's law the mean latency is then
//   N / throughput.
// - open loop (rate R > 0): the workers share a fixed schedule of R calls per
//   second (worker w sends at start + (w + i * N) / R for its i-th call), the
//   way a fleet of independent clients offers load. A call is timed from its
//   scheduled start when the worker is behind schedule (its last call overran),
//   so a server that falls behind is charged for the wait instead of the load
//   quietly dropping ("coordinated omission"; wrk2 and ghz --rps do the same);
//   a call on time is timed from when it is sent.

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace motion::client {

struct LoadTestOptions {
  int workers = 4;
  double duration_s = 10;
  double rate_per_s = 0;  // 0: closed loop
};

struct LoadTestResult {
  std::vector<double> latencies_ms;   // successful calls
  std::map<std::string, int> errors;  // message -> count
  int64_t behind_schedule = 0;        // open loop: calls sent after their scheduled start
  double elapsed_s = 0;
  int failed() const;
};

// One call: an empty string on success, else the error to count.
using LoadTestCall = std::function<std::string()>;

// make_call(w) runs once per worker, on that worker's thread, before the clock starts.
LoadTestResult run_load_test(const LoadTestOptions& options, const std::function<LoadTestCall(int worker)>& make_call);

// An asynchronous call: sends one call and returns; `done` runs once when the
// call has ended (on any thread, or inside the call itself), with an empty
// string on success, else the error to count.
using LoadTestDone = std::function<void(std::string error)>;
using AsyncLoadTestCall = std::function<void(LoadTestDone done)>;

// The closed loop with asynchronous calls: each worker's next call is sent
// from the completion of its last, so N calls are in flight without a thread
// each (the load generator's own thread hand-offs then cost the machine it
// shares with the server less). make_call(w) runs once per worker on the
// calling thread before the clock starts; options.rate_per_s must be 0.
LoadTestResult run_async_load_test(const LoadTestOptions& options,
                                   const std::function<AsyncLoadTestCall(int worker)>& make_call);

// Open loop: when worker w of N sends its i-th call, as an offset from the start.
std::chrono::nanoseconds scheduled_send(int worker, int workers, int64_t index, double rate_per_s);

// The nearest-rank percentile p in [0, 1] of v (reorders v); 0 for an empty v.
double percentile(std::vector<double>& v, double p);

}  // namespace motion::client
