// DynamicBatcher: requests for the same model, version and settings that
// arrive within a short window run as one batch (as Triton's dynamic
// batcher). Nothing of its own runs: the request worker that opens a batch
// (the first to add a request under a key) holds it open until it is full
// (max_batch units: motions or sequences) or max_delay has passed since it
// opened, then runs it; workers that add to an open batch return at once,
// their requests answered when the batch has run. A request whose units
// would take the open batch past max_batch closes it (its worker runs it
// now) and opens the next. With max_batch 1 every request runs alone, at once.
#pragma once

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

template <class Item>
class DynamicBatcher {
 public:
  // Runs a closed batch: the items in arrival order.
  using RunBatch = std::function<void(std::vector<Item>& items)>;

  // Adds `item` (of `units` >= 1) to the open batch of `key`; see the header comment.
  void add(const std::string& key, Item item, uint32_t units, const BatchSettings& settings, const RunBatch& run) {
    std::unique_lock lock(mutex_);
    const auto it = open_.find(key);
    if (it != open_.end()) {
      Batch& open = *it->second;
      if (open.units + units <= open.max_units) {
        open.items.push_back(std::move(item));
        open.units += units;
        if (open.units >= open.max_units) close(it);
        return;
      }
      close(it);
    }
    auto batch = std::make_shared<Batch>();
    batch->items.push_back(std::move(item));
    batch->units = units;
    batch->max_units = settings.max_batch;
    if (units < settings.max_batch && settings.max_delay.count() > 0) {
      open_[key] = batch;
      batch->ready.wait_until(lock, std::chrono::steady_clock::now() + settings.max_delay,
                              [&] { return batch->closed; });
      if (!batch->closed) close(open_.find(key));
    }
    std::vector<Item> items = std::move(batch->items);
    lock.unlock();
    run(items);
  }

  // Batches open right now (for tests and metrics).
  std::size_t open_batches() const {
    std::lock_guard lock(mutex_);
    return open_.size();
  }

 private:
  struct Batch {
    std::vector<Item> items;
    uint32_t units = 0, max_units = 1;
    bool closed = false;
    std::condition_variable ready;
  };
  using Open = typename std::map<std::string, std::shared_ptr<Batch>>::iterator;

  // Under mutex_: no more items join; its worker runs it.
  void close(Open it) {
    it->second->closed = true;
    it->second->ready.notify_one();
    open_.erase(it);
  }

  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<Batch>> open_;
};

}  // namespace motion::server
