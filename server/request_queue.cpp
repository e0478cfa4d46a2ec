#include "server/request_queue.h"

#include <stdexcept>

namespace motion::server {

RequestQueue::RequestQueue(int workers, std::size_t capacity, std::size_t byte_budget)
    : capacity_(capacity), byte_budget_(byte_budget) {
  if (workers < 1) throw std::invalid_argument("request queue: workers must be >= 1");
  if (capacity < 1) throw std::invalid_argument("request queue: capacity must be >= 1");
  threads_.reserve(static_cast<std::size_t>(workers));
  for (int i = 0; i < workers; ++i) threads_.emplace_back([this] { serve(); });
}

RequestQueue::~RequestQueue() {
  {
    std::lock_guard lock(mutex_);
    closing_ = true;
  }
  ready_.notify_all();
  for (auto& t : threads_) t.join();
}

bool RequestQueue::submit(std::function<void()> work, std::size_t bytes, Refusal* why) {
  Refusal refusal = Refusal::kNone;
  {
    std::lock_guard lock(mutex_);
    if (closing_) {
      refusal = Refusal::kClosing;
    } else if (queue_.size() >= capacity_) {
      refusal = Refusal::kFull;
    } else if (byte_budget_ > 0 && bytes_in_flight_ > 0 && bytes_in_flight_ + bytes > byte_budget_) {
      refusal = Refusal::kBytes;
    } else {
      bytes_in_flight_ += bytes;
      queue_.push_back({std::move(work), bytes});
    }
  }
  if (why) *why = refusal;
  if (refusal != Refusal::kNone) return false;
  ready_.notify_one();
  return true;
}

bool RequestQueue::pop(Item& item) {
  if (queue_.empty()) return false;
  item = std::move(queue_.front());
  queue_.pop_front();
  return true;
}

std::size_t RequestQueue::waiting() const {
  std::lock_guard lock(mutex_);
  return queue_.size();
}

std::size_t RequestQueue::bytes_in_flight() const {
  std::lock_guard lock(mutex_);
  return bytes_in_flight_;
}

void RequestQueue::run(Item& item) {
  item.work();
  std::lock_guard lock(mutex_);
  bytes_in_flight_ -= item.bytes;
}

bool RequestQueue::run_one() {
  Item item;
  {
    std::lock_guard lock(mutex_);
    if (!pop(item)) return false;
  }
  run(item);
  return true;
}

void RequestQueue::serve() {
  for (;;) {
    Item item;
    {
      std::unique_lock lock(mutex_);
      ready_.wait(lock, [this] { return closing_ || !queue_.empty(); });
      if (!pop(item)) return;  // closing, and nothing left to run
    }
    run(item);
  }
}

}  // namespace motion::server
