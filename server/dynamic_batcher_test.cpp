// DynamicBatcher: requests under one key join the open batch until it is
// full or its delay has passed; the opener runs it; a request that does not
// fit closes it and opens the next; keys never mix; max_batch 1 runs alone;
// the opener runs the waiting requests itself while it holds its batch open;
// a request uncounted as coming on arrival still joins.
#include "server/dynamic_batcher.h"

#include <gtest/gtest.h>

#include <atomic>
#include <deque>
#include <future>
#include <memory>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace motion::server {
namespace {

using namespace std::chrono_literals;

struct Ran {
  std::mutex mutex;
  std::vector<std::vector<int>> batches;
  DynamicBatcher<int>::RunBatch run() {
    return [this](std::vector<int>& items) {
      std::lock_guard lock(mutex);
      batches.push_back(items);
    };
  }
  std::size_t count() {
    std::lock_guard lock(mutex);
    return batches.size();
  }
};

void wait_for_open_batches(const DynamicBatcher<int>& batcher, std::size_t n) {
  while (batcher.open_batches() != n) std::this_thread::yield();
}

TEST(DynamicBatcherTest, AFullBatchRunsAtOnceOnTheOpenersThread) {
  DynamicBatcher<int> batcher;
  Ran ran;
  const BatchSettings settings{3, 10s};
  std::thread::id runner;
  auto opener = std::async(std::launch::async, [&] {
    batcher.add("k", 1, 1, settings, [&](std::vector<int>& items) {
      runner = std::this_thread::get_id();
      ran.run()(items);
    });
    return std::this_thread::get_id();
  });
  wait_for_open_batches(batcher, 1);
  const auto start = std::chrono::steady_clock::now();
  batcher.add("k", 2, 1, settings, ran.run());  // joins and returns at once
  EXPECT_EQ(ran.count(), 0u);
  batcher.add("k", 3, 1, settings, ran.run());  // fills it
  EXPECT_EQ(opener.get(), runner);
  EXPECT_LT(std::chrono::steady_clock::now() - start, 5s);
  ASSERT_EQ(ran.batches.size(), 1u);
  EXPECT_EQ(ran.batches[0], (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(batcher.open_batches(), 0u);
}

TEST(DynamicBatcherTest, AnOpenBatchRunsWhenItsDelayHasPassed) {
  DynamicBatcher<int> batcher;
  Ran ran;
  const auto start = std::chrono::steady_clock::now();
  batcher.add("k", 1, 1, {8, 30ms}, ran.run());
  EXPECT_GE(std::chrono::steady_clock::now() - start, 30ms);
  ASSERT_EQ(ran.batches.size(), 1u);
  EXPECT_EQ(ran.batches[0], std::vector<int>{1});
}

TEST(DynamicBatcherTest, ABatchDoesNotWaitWhenNothingMoreIsComing) {
  std::atomic<bool> coming{false};
  DynamicBatcher<int> batcher([&] { return coming.load(); });
  Ran ran;
  const auto start = std::chrono::steady_clock::now();
  batcher.add("k", 1, 1, {8, 10s}, ran.run());  // alone at once
  EXPECT_LT(std::chrono::steady_clock::now() - start, 5s);
  EXPECT_EQ(ran.batches.at(0), std::vector<int>{1});
  // Opened while more were coming, closed when a join finds none left (the last one joined).
  coming = true;
  auto opener = std::async(std::launch::async, [&] { batcher.add("k", 2, 1, {8, 10s}, ran.run()); });
  wait_for_open_batches(batcher, 1);
  coming = false;
  batcher.add("k", 3, 1, {8, 10s}, ran.run());
  opener.get();
  EXPECT_EQ(ran.batches.at(1), (std::vector<int>{2, 3}));
  EXPECT_LT(std::chrono::steady_clock::now() - start, 5s);
  // And by the opener's own poll, with no join.
  coming = true;
  auto polled = std::async(std::launch::async, [&] { batcher.add("k", 4, 1, {8, 10s}, ran.run()); });
  wait_for_open_batches(batcher, 1);
  coming = false;
  polled.get();
  EXPECT_EQ(ran.batches.at(2), std::vector<int>{4});
  EXPECT_LT(std::chrono::steady_clock::now() - start, 5s);
}

// A request on its way stops counting as coming under the batcher's lock, so the opener's poll never
// sees it neither coming nor joined (and closes the batch without it).
TEST(DynamicBatcherTest, ARequestUncountedOnArrivalStillJoinsTheOpenBatch) {
  std::atomic<int> coming{1};
  DynamicBatcher<int> batcher([&] { return coming.load() > 0; });
  Ran ran;
  auto opener = std::async(std::launch::async, [&] { batcher.add("k", 1, 1, {8, 10s}, ran.run()); });
  wait_for_open_batches(batcher, 1);
  // Many of the opener's polls (every kPoll) fall inside this arrival.
  batcher.add("k", 2, 1, {8, 10s}, ran.run(), [&] {
    --coming;
    std::this_thread::sleep_for(20 * DynamicBatcher<int>::kPoll);
  });
  opener.get();
  ASSERT_EQ(ran.batches.size(), 1u);
  EXPECT_EQ(ran.batches[0], (std::vector<int>{1, 2}));
}

TEST(DynamicBatcherTest, ARequestThatDoesNotFitClosesTheBatchAndOpensTheNext) {
  DynamicBatcher<int> batcher;
  Ran ran;
  const BatchSettings settings{4, 10s};
  auto first = std::async(std::launch::async, [&] { batcher.add("k", 1, 3, settings, ran.run()); });
  wait_for_open_batches(batcher, 1);
  auto second = std::async(std::launch::async, [&] { batcher.add("k", 2, 2, settings, ran.run()); });
  first.get();  // closed by the second, which did not fit
  EXPECT_EQ(ran.batches.at(0), std::vector<int>{1});
  wait_for_open_batches(batcher, 1);
  batcher.add("k", 3, 2, settings, ran.run());  // fills the second's batch
  second.get();
  EXPECT_EQ(ran.batches.at(1), (std::vector<int>{2, 3}));
}

TEST(DynamicBatcherTest, KeysDoNotMixAndMaxBatchOneRunsAlone) {
  DynamicBatcher<int> batcher;
  Ran ran;
  auto a = std::async(std::launch::async, [&] { batcher.add("a", 1, 1, {2, 10s}, ran.run()); });
  wait_for_open_batches(batcher, 1);
  auto b = std::async(std::launch::async, [&] { batcher.add("b", 2, 1, {2, 10s}, ran.run()); });
  wait_for_open_batches(batcher, 2);
  batcher.add("c", 5, 1, {1, 10s}, ran.run());  // alone, at once
  EXPECT_EQ(ran.batches.at(0), std::vector<int>{5});
  batcher.add("b", 3, 1, {2, 10s}, ran.run());
  b.get();
  batcher.add("a", 4, 1, {2, 10s}, ran.run());
  a.get();
  EXPECT_EQ(ran.batches.at(1), (std::vector<int>{2, 3}));
  EXPECT_EQ(ran.batches.at(2), (std::vector<int>{1, 4}));
  // A request larger than max_batch runs alone too.
  batcher.add("a", 6, 5, {2, 10s}, ran.run());
  EXPECT_EQ(ran.batches.at(3), std::vector<int>{6});
}

// Requests waiting for the batcher (key, item), as the request queue holds them for `help`.
struct Waiting {
  std::deque<std::pair<std::string, int>> requests;
  bool coming() const { return !requests.empty(); }
};

TEST(DynamicBatcherTest, TheOpenerRunsTheWaitingRequestsItselfAndTheyJoinItsBatch) {
  Waiting waiting;
  Ran ran;
  const BatchSettings settings{8, 10s};
  std::unique_ptr<DynamicBatcher<int>> batcher;
  std::vector<std::thread::id> helpers;
  batcher = std::make_unique<DynamicBatcher<int>>([&] { return waiting.coming(); },
                                                  [&] {
                                                    if (waiting.requests.empty()) return false;
                                                    const auto [key, item] = waiting.requests.front();
                                                    waiting.requests.pop_front();
                                                    helpers.push_back(std::this_thread::get_id());
                                                    batcher->add(key, item, 1, settings, ran.run());
                                                    return true;
                                                  });
  waiting.requests = {{"k", 2}, {"k", 3}};
  const auto start = std::chrono::steady_clock::now();
  batcher->add("k", 1, 1, settings, ran.run());
  EXPECT_LT(std::chrono::steady_clock::now() - start, 5s);  // closed when the last waiting one joined
  ASSERT_EQ(ran.batches.size(), 1u);
  EXPECT_EQ(ran.batches[0], (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(helpers, std::vector<std::thread::id>(2, std::this_thread::get_id()));
}

TEST(DynamicBatcherTest, AWaitingRequestOfAnotherKeyRunsAtOnceOnTheHoldersThread) {
  Waiting waiting;
  Ran ran;
  const BatchSettings settings{8, 10s};
  std::unique_ptr<DynamicBatcher<int>> batcher;
  batcher = std::make_unique<DynamicBatcher<int>>([&] { return waiting.coming(); },
                                                  [&] {
                                                    if (waiting.requests.empty()) return false;
                                                    const auto [key, item] = waiting.requests.front();
                                                    waiting.requests.pop_front();
                                                    batcher->add(key, item, 1, settings, ran.run());
                                                    return true;
                                                  });
  waiting.requests = {{"j", 2}, {"j", 3}, {"k", 4}};
  batcher->add("k", 1, 1, settings, ran.run());
  // "j" is not held open inside the "k" batch's wait: each of its requests ran alone, then "k" closed.
  ASSERT_EQ(ran.batches.size(), 3u);
  EXPECT_EQ(ran.batches[0], std::vector<int>{2});
  EXPECT_EQ(ran.batches[1], std::vector<int>{3});
  EXPECT_EQ(ran.batches[2], (std::vector<int>{1, 4}));
  EXPECT_EQ(batcher->open_batches(), 0u);
}

}  // namespace
}  // namespace motion::server
