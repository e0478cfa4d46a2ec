#include "client/load_test.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

namespace motion::client {
namespace {

TEST(ScheduledSend, SpreadsTheRateRoundRobinOverTheWorkers) {
  // 1,000 calls/s over 4 workers: one call every millisecond, worker w takes calls w, w + 4, ...
  using std::chrono::nanoseconds;
  EXPECT_EQ(scheduled_send(0, 4, 0, 1000), nanoseconds(0));
  EXPECT_EQ(scheduled_send(1, 4, 0, 1000), nanoseconds(1'000'000));
  EXPECT_EQ(scheduled_send(3, 4, 0, 1000), nanoseconds(3'000'000));
  EXPECT_EQ(scheduled_send(0, 4, 1, 1000), nanoseconds(4'000'000));
  EXPECT_EQ(scheduled_send(2, 4, 10, 1000), nanoseconds(42'000'000));
  // Every slot of the schedule is taken exactly once.
  std::set<int64_t> slots;
  for (int w = 0; w < 3; ++w)
    for (int64_t i = 0; i < 100; ++i) slots.insert(scheduled_send(w, 3, i, 250).count());
  EXPECT_EQ(slots.size(), 300u);
  EXPECT_EQ(*slots.rbegin(), 299 * 4'000'000);
}

TEST(Percentile, NearestRank) {
  std::vector<double> v;
  EXPECT_EQ(percentile(v, 0.5), 0);
  for (int i = 100; i >= 1; --i) v.push_back(i);
  EXPECT_EQ(percentile(v, 0), 1);
  EXPECT_EQ(percentile(v, 0.5), 51);  // rank 0.5 * 99 + 0.5 = 50 (0-based)
  EXPECT_EQ(percentile(v, 0.99), 99);
  EXPECT_EQ(percentile(v, 1), 100);
}

TEST(LoadTest, ClosedLoopCountsSuccessesAndErrorsPerWorker) {
  std::atomic<int> built{0};
  std::atomic<int> calls{0};
  LoadTestOptions o;
  o.workers = 3;
  o.duration_s = 0.05;
  const LoadTestResult r = run_load_test(o, [&](int w) -> LoadTestCall {
    ++built;
    return [&calls, w] {
      ++calls;
      return w == 2 ? std::string("UNAVAILABLE: down") : std::string();
    };
  });
  EXPECT_EQ(built.load(), 3);
  EXPECT_GT(r.latencies_ms.size(), 0u);
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors.begin()->first, "UNAVAILABLE: down");
  EXPECT_EQ(static_cast<int>(r.latencies_ms.size()) + r.failed(), calls.load());
  EXPECT_GE(r.elapsed_s, 0.05);
  EXPECT_EQ(r.behind_schedule, 0);
}

TEST(LoadTest, OpenLoopSendsTheScheduleAndNoMore) {
  // 200 calls/s for 0.1 s: exactly the 20 scheduled calls, however fast they return.
  std::atomic<int> calls{0};
  LoadTestOptions o;
  o.workers = 2;
  o.duration_s = 0.1;
  o.rate_per_s = 200;
  const LoadTestResult r = run_load_test(o, [&](int) -> LoadTestCall {
    return [&calls] {
      ++calls;
      return std::string();
    };
  });
  EXPECT_EQ(calls.load(), 20);
  EXPECT_EQ(r.latencies_ms.size(), 20u);
}

TEST(LoadTest, OpenLoopChargesAnOverrunningServerForTheWait) {
  // One worker offered 1,000 calls/s against calls that take 5 ms: each call after the
  // first starts behind schedule and is timed from its slot, so the latencies grow.
  LoadTestOptions o;
  o.workers = 1;
  o.duration_s = 0.02;
  o.rate_per_s = 1000;
  const LoadTestResult r = run_load_test(o, [](int) -> LoadTestCall {
    return [] {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      return std::string();
    };
  });
  ASSERT_EQ(r.latencies_ms.size(), 20u);
  // Every call after the first is behind; the first too when the worker started late (a loaded machine).
  EXPECT_GE(r.behind_schedule, 19);
  // The 20th call was due at 19 ms and started after 19 calls of >= 5 ms: >= 95 - 19 ms late.
  EXPECT_GE(r.latencies_ms.back(), 19 * 5 - 19 + 5);
}

TEST(LoadTest, RefusesBadOptions) {
  const auto call = [](int) -> LoadTestCall { return [] { return std::string(); }; };
  LoadTestOptions o;
  o.workers = 0;
  EXPECT_THROW(run_load_test(o, call), std::invalid_argument);
  o = LoadTestOptions();
  o.duration_s = 0;
  EXPECT_THROW(run_load_test(o, call), std::invalid_argument);
  o = LoadTestOptions();
  o.rate_per_s = -1;
  EXPECT_THROW(run_load_test(o, call), std::invalid_argument);
}

TEST(AsyncLoadTest, AnswersInsideTheCallLoopWithoutGrowingTheStack) {
  // Calls answered before they return (as a call that fails at once is): 0.05 s of them on one worker
  // run through a loop, so every call starts at the same stack depth; a nested call per answer would
  // take each one deeper than the last.
  std::atomic<int> calls{0};
  std::atomic<std::uintptr_t> deepest{UINTPTR_MAX}, shallowest{0};
  LoadTestOptions o;
  o.workers = 2;
  o.duration_s = 0.05;
  const LoadTestResult r = run_async_load_test(o, [&](int w) -> AsyncLoadTestCall {
    return [&, w](LoadTestDone done) {
      ++calls;
      const auto frame = reinterpret_cast<std::uintptr_t>(__builtin_frame_address(0));
      deepest = std::min(deepest.load(), frame);
      shallowest = std::max(shallowest.load(), frame);
      done(w == 1 ? std::string("UNAVAILABLE: down") : std::string());
    };
  });
  // Enough calls that nesting would have moved the frame by far more than the bound below.
  ASSERT_GT(calls.load(), 200);
  EXPECT_LT(shallowest.load() - deepest.load(), 4096u);
  EXPECT_EQ(static_cast<int>(r.latencies_ms.size()) + r.failed(), calls.load());
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors.begin()->first, "UNAVAILABLE: down");
  EXPECT_GE(r.elapsed_s, 0.05);
}

TEST(AsyncLoadTest, AnswersFromAnotherThreadKeepOneCallInFlightPerWorker) {
  // Each call answered 1 ms later by a thread of its own: a worker's next call is sent only then.
  std::atomic<int> in_flight{0}, most{0}, calls{0};
  std::mutex mutex;
  std::vector<std::thread> answering;
  LoadTestOptions o;
  o.workers = 3;
  o.duration_s = 0.05;
  const LoadTestResult r = run_async_load_test(o, [&](int) -> AsyncLoadTestCall {
    return [&](LoadTestDone done) {
      ++calls;
      most = std::max(most.load(), ++in_flight);
      std::lock_guard lock(mutex);
      answering.emplace_back([&in_flight, done = std::move(done)] {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        --in_flight;
        done("");
      });
    };
  });
  for (auto& t : answering) t.join();
  EXPECT_LE(most.load(), 3);
  EXPECT_EQ(static_cast<int>(r.latencies_ms.size()), calls.load());
  EXPECT_GE(*std::min_element(r.latencies_ms.begin(), r.latencies_ms.end()), 1.0);
  // At most 50 rounds of >= 1 ms on each worker.
  EXPECT_LE(calls.load(), 3 * 51);
  EXPECT_GE(calls.load(), 3);
}

TEST(AsyncLoadTest, RefusesAnOpenLoop) {
  LoadTestOptions o;
  o.rate_per_s = 100;
  EXPECT_THROW(run_async_load_test(o, [](int) -> AsyncLoadTestCall { return [](LoadTestDone done) { done(""); }; }),
               std::invalid_argument);
}

}  // namespace
}  // namespace motion::client
