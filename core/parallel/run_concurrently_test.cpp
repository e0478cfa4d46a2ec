// run_concurrently: every task once, on more than one thread when there are
// threads, with the caller's grad mode, ops inside serial, errors rethrown.
#include "core/parallel/run_concurrently.h"

#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include "core/autograd/grad_mode.h"
#include "core/parallel/thread_pool.h"

namespace motion {
namespace {

class RunConcurrentlyTest : public ::testing::Test {
 protected:
  void TearDown() override { set_num_threads(threads_); }
  int threads_ = num_threads();
};

TEST_F(RunConcurrentlyTest, RunsEveryTaskOnceSpreadOverTheThreads) {
  set_num_threads(2);
  std::vector<std::atomic<int>> runs(5);
  std::mutex mutex;
  std::set<std::thread::id> seen;
  std::vector<std::function<void()>> tasks;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    tasks.push_back([&, i] {
      ++runs[i];
      std::lock_guard<std::mutex> lock(mutex);
      seen.insert(std::this_thread::get_id());
    });
  }
  run_concurrently(tasks);
  for (const auto& r : runs) EXPECT_EQ(r.load(), 1);
  EXPECT_EQ(seen.size(), 2u);
}

TEST_F(RunConcurrentlyTest, TasksSeeTheCallersGradModeAndRunTheirOpsSerially) {
  set_num_threads(2);
  std::atomic<int> with_grad{0}, chunks{0};
  std::vector<std::function<void()>> tasks(2, [&] {
    if (GradMode::enabled()) ++with_grad;
    parallel_for(100, 1, [&](int64_t, int64_t) { ++chunks; });
  });
  {
    NoGradGuard no_grad;
    run_concurrently(tasks);
  }
  EXPECT_EQ(with_grad.load(), 0);
  EXPECT_EQ(chunks.load(), 2);  // one chunk per task: nested loops do not split
  run_concurrently(tasks);
  EXPECT_EQ(with_grad.load(), 2);
}

TEST_F(RunConcurrentlyTest, OneThreadRunsTheTasksInOrderAndErrorsReachTheCaller) {
  set_num_threads(1);
  std::vector<int> order;
  run_concurrently({[&] { order.push_back(0); }, [&] { order.push_back(1); }, [&] { order.push_back(2); }});
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2}));
  set_num_threads(2);
  EXPECT_THROW(run_concurrently({[] {}, [] { throw std::runtime_error("task failed"); }}), std::runtime_error);
}

}  // namespace
}  // namespace motion
