#include "server/request_queue.h"

#include <stdexcept>

namespace motion::server {

RequestQueue::RequestQueue(int workers, std::size_t capacity) : capacity_(capacity) {
  if (workers < 1) throw std::invalid_argument("request queue: workers must be >= 1");
  if (capacity < 1) throw std::invalid_argument("request queue: capacity must be >= 1");
  threads_.reserve(static_cast<std::size_t>(workers));
  for (int i = 0; i < workers; ++i) threads_.emplace_back([this] { run(); });
}

RequestQueue::~RequestQueue() {
  {
    std::lock_guard lock(mutex_);
    closing_ = true;
  }
  ready_.notify_all();
  for (auto& t : threads_) t.join();
}

bool RequestQueue::submit(std::function<void()> work) {
  {
    std::lock_guard lock(mutex_);
    if (closing_ || queue_.size() >= capacity_) return false;
    queue_.push_back(std::move(work));
  }
  ready_.notify_one();
  return true;
}

bool RequestQueue::pop(std::function<void()>& work) {
  if (queue_.empty()) return false;
  work = std::move(queue_.front());
  queue_.pop_front();
  return true;
}

std::size_t RequestQueue::waiting() const {
  std::lock_guard lock(mutex_);
  return queue_.size();
}

void RequestQueue::run() {
  for (;;) {
    std::function<void()> work;
    {
      std::unique_lock lock(mutex_);
      ready_.wait(lock, [this] { return closing_ || !queue_.empty(); });
      if (!pop(work)) return;  // closing, and nothing left to run
    }
    work();
  }
}

}  // namespace motion::server
