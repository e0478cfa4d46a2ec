// DynamicBatcher: requests for the same model, version and settings that
// arrive within a short window run as one batch (as Triton's dynamic
// batcher). Nothing of its own runs: the request worker that opens a batch
// (the first to add a request under a key) holds it open until it is full
// (max_batch units: motions or sequences) or max_delay has passed since it
// opened, then runs it; workers that add to an open batch return at once,
// their requests answered when the batch has run. A request whose units
// would take the open batch past max_batch closes it (its worker runs it
// now) and opens the next. With max_batch 1 every request runs alone, at once.
// A batch also closes as soon as `more_coming` says no request is on its way
// that could join it (none waits in the request queue or is being checked),
// so a lone request does not wait out the delay: it bounds the wait when
// requests are coming but slow to join. The opener asks at every join and
// every kPoll. While it holds a batch open the opener also runs waiting
// requests itself (`help`: the next one from the request queue, which joins
// the batch when it shares the key), so a batch gathers what is queued
// without a hand-off to another worker. A request that the holder runs and
// that opens a batch of its own (another key) does not hold it open: it runs
// at once, on the holder's thread.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace motion::server {

struct BatchSettings {
  uint32_t max_batch = 1;                  // units per batch; 1: batching off
  std::chrono::microseconds max_delay{0};  // how long an open batch waits for more
  bool operator==(const BatchSettings&) const = default;
};

// Whether this thread holds a batch open (of any DynamicBatcher): the requests it runs meanwhile do not.
inline bool& holding_here() {
  static thread_local bool holding = false;
  return holding;
}

template <class Item>
class DynamicBatcher {
 public:
  // Runs a closed batch: the items in arrival order.
  using RunBatch = std::function<void(std::vector<Item>& items)>;
  static constexpr std::chrono::microseconds kPoll{100};

  // more_coming: whether a request that could join may still arrive (always, by default);
  // help: runs one waiting request on the opener's thread, false when none waits (none, by default).
  explicit DynamicBatcher(
      std::function<bool()> more_coming = [] { return true; }, std::function<bool()> help = {})
      : more_coming_(std::move(more_coming)), help_(std::move(help)) {}

  // Adds `item` (of `units` >= 1) to the open batch of `key`; see the header comment. `arrived` (when
  // given) runs first under the batcher's lock: a caller that counts the requests on their way for
  // more_coming uncounts this one there, so no holder sees it neither coming nor joined.
  void add(const std::string& key, Item item, uint32_t units, const BatchSettings& settings, const RunBatch& run,
           const std::function<void()>& arrived = {}) {
    std::unique_lock lock(mutex_);
    if (arrived) arrived();
    const auto it = open_.find(key);
    if (it != open_.end()) {
      Batch& open = *it->second;
      if (open.units + units <= open.max_units) {
        open.items.push_back(std::move(item));
        open.units += units;
        if (open.units >= open.max_units || !more_coming_()) close(it);
        return;
      }
      close(it);
    }
    auto batch = std::make_shared<Batch>();
    batch->items.push_back(std::move(item));
    batch->units = units;
    batch->max_units = settings.max_batch;
    if (units < settings.max_batch && settings.max_delay.count() > 0 && !holding_here() && more_coming_()) {
      open_[key] = batch;
      open_count_ = open_.size();
      {
        const HoldingHere holding;
        hold_open(lock, *batch, std::chrono::steady_clock::now() + settings.max_delay);
      }
      if (!batch->closed) close(open_.find(key));
    }
    std::vector<Item> items = std::move(batch->items);
    lock.unlock();
    run(items);
  }

  // Batches open right now, each holding its opener's thread (lock-free: more_coming may ask).
  std::size_t open_batches() const { return open_count_; }

 private:
  struct Batch {
    std::vector<Item> items;
    uint32_t units = 0, max_units = 1;
    bool closed = false;
    std::condition_variable ready;
  };
  using Open = typename std::map<std::string, std::shared_ptr<Batch>>::iterator;
  // Marks this thread as holding a batch open while it exists.
  struct HoldingHere {
    HoldingHere() { holding_here() = true; }
    ~HoldingHere() { holding_here() = false; }
    HoldingHere(const HoldingHere&) = delete;
    HoldingHere& operator=(const HoldingHere&) = delete;
  };

  // Under `lock`: until the batch is closed, `until` has passed or nothing more is coming;
  // meanwhile the waiting requests run here, one by one (without the lock).
  void hold_open(std::unique_lock<std::mutex>& lock, Batch& batch, std::chrono::steady_clock::time_point until) {
    for (;;) {
      const auto now = std::chrono::steady_clock::now();
      if (batch.closed || now >= until) return;
      if (help_) {
        lock.unlock();
        const bool helped = help_();
        lock.lock();
        if (helped) continue;
        if (batch.closed) return;
      }
      batch.ready.wait_until(lock, std::min(until, now + kPoll), [&] { return batch.closed; });
      if (!batch.closed && !more_coming_()) return;
    }
  }

  // Under mutex_: no more items join; its worker runs it.
  void close(Open it) {
    it->second->closed = true;
    it->second->ready.notify_one();
    open_.erase(it);
    open_count_ = open_.size();
  }

  std::function<bool()> more_coming_;
  std::function<bool()> help_;
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<Batch>> open_;
  std::atomic<std::size_t> open_count_{0};  // open_.size(), written under mutex_
};

}  // namespace motion::server
