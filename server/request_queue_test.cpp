#include "server/request_queue.h"

#include <gtest/gtest.h>

#include <atomic>
#include <future>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

namespace motion::server {
namespace {

TEST(RequestQueue, RunsEverySubmittedWorkOnItsWorkers) {
  std::atomic<int> ran{0};
  std::mutex mutex;
  std::vector<std::thread::id> threads;
  {
    RequestQueue queue(2, 1000);
    EXPECT_EQ(queue.workers(), 2);
    EXPECT_EQ(queue.capacity(), 1000u);
    for (int i = 0; i < 200; ++i) {
      ASSERT_TRUE(queue.submit([&] {
        ++ran;
        std::lock_guard lock(mutex);
        threads.push_back(std::this_thread::get_id());
      }));
    }
  }  // the destructor runs what is still queued
  EXPECT_EQ(ran.load(), 200);
  for (const auto& id : threads) EXPECT_NE(id, std::this_thread::get_id());
}

TEST(RequestQueue, RefusesWhenCapacityRequestsAreWaiting) {
  RequestQueue queue(1, 2);
  std::promise<void> release;
  std::shared_future<void> released = release.get_future().share();
  std::promise<void> started;
  // The worker takes the first one and blocks in it: it no longer waits.
  ASSERT_TRUE(queue.submit([&] {
    started.set_value();
    released.wait();
  }));
  started.get_future().wait();
  std::atomic<int> ran{0};
  EXPECT_TRUE(queue.submit([&] { ++ran; }));
  EXPECT_TRUE(queue.submit([&] { ++ran; }));
  EXPECT_EQ(queue.waiting(), 2u);
  EXPECT_FALSE(queue.submit([&] { ran += 100; }));  // full: dropped, never run
  EXPECT_EQ(queue.waiting(), 2u);
  release.set_value();
  while (ran.load() < 2) std::this_thread::yield();
  EXPECT_EQ(queue.waiting(), 0u);
  EXPECT_TRUE(queue.submit([&] { ++ran; }));  // room again
  while (ran.load() < 3) std::this_thread::yield();
  EXPECT_EQ(ran.load(), 3);
}

TEST(RequestQueue, RunsInArrivalOrderOnOneWorker) {
  std::vector<int> order;
  {
    RequestQueue queue(1, 100);
    for (int i = 0; i < 50; ++i) ASSERT_TRUE(queue.submit([&order, i] { order.push_back(i); }));
  }
  ASSERT_EQ(order.size(), 50u);
  for (int i = 0; i < 50; ++i) EXPECT_EQ(order[static_cast<std::size_t>(i)], i);
}

TEST(RequestQueue, RefusesBadSizes) {
  EXPECT_THROW(RequestQueue(0, 1), std::invalid_argument);
  EXPECT_THROW(RequestQueue(1, 0), std::invalid_argument);
}

// The queue once bounded calls, not bytes (64 queued 16 MiB requests are 1 GiB).
TEST(RequestQueue, RefusesWorkThatWouldTakeTheBytesInFlightPastTheBudget) {
  RequestQueue queue(1, 100, 1000);
  std::promise<void> release;
  std::shared_future<void> released = release.get_future().share();
  std::promise<void> started;
  ASSERT_TRUE(queue.submit(
      [&] {
        started.set_value();
        released.wait();
      },
      600));
  started.get_future().wait();
  EXPECT_EQ(queue.bytes_in_flight(), 600u);  // running work still holds its bytes
  RequestQueue::Refusal why = RequestQueue::Refusal::kNone;
  EXPECT_FALSE(queue.submit([] {}, 500, &why));
  EXPECT_EQ(why, RequestQueue::Refusal::kBytes);
  EXPECT_TRUE(queue.submit([] {}, 400, &why));
  EXPECT_EQ(why, RequestQueue::Refusal::kNone);
  release.set_value();
  while (queue.bytes_in_flight() > 0) std::this_thread::yield();
  // Alone, a request larger than the budget is admitted (the message limit bounds it).
  EXPECT_TRUE(queue.submit([] {}, 5000));
}

TEST(RequestQueue, RunOneRunsTheOldestWaitingWorkOnTheCallersThread) {
  RequestQueue queue(1, 10, 1000);
  std::promise<void> release;
  std::shared_future<void> released = release.get_future().share();
  std::promise<void> started;
  // The work keeps its own copy of the future: the queue's worker may still wait on it as the test ends.
  ASSERT_TRUE(queue.submit([released, &started] {
    started.set_value();
    released.wait();
  }));
  started.get_future().wait();  // the worker is busy: what follows waits
  std::vector<int> order;
  std::thread::id ran_on;
  ASSERT_TRUE(queue.submit([&] { order.push_back(1), ran_on = std::this_thread::get_id(); }, 100));
  ASSERT_TRUE(queue.submit([&] { order.push_back(2); }, 200));
  EXPECT_EQ(queue.bytes_in_flight(), 300u);
  EXPECT_TRUE(queue.run_one());
  EXPECT_EQ(order, std::vector<int>{1});
  EXPECT_EQ(ran_on, std::this_thread::get_id());
  EXPECT_EQ(queue.bytes_in_flight(), 200u);  // its bytes released once it has run
  EXPECT_TRUE(queue.run_one());
  EXPECT_FALSE(queue.run_one());  // none waits
  EXPECT_EQ(order, (std::vector<int>{1, 2}));
  EXPECT_EQ(queue.waiting(), 0u);
  release.set_value();
}

}  // namespace
}  // namespace motion::server
