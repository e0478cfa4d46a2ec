// For tests: a RequestQueue whose every worker is held busy, so that the
// calls a test sends wait in the queue until it lets the workers go.
#pragma once

#include <gtest/gtest.h>

#include <future>

#include "server/request_queue.h"

namespace motion::server {

// Occupies every request worker of the queue until release() (or destruction).
class QueueBlocker {
 public:
  explicit QueueBlocker(RequestQueue& queue) {
    for (int w = 0; w < queue.workers(); ++w) {
      std::promise<void> started;
      std::future<void> running = started.get_future();
      // The work keeps its own copy of the future: the blocker may be destroyed while a worker still waits on it.
      EXPECT_TRUE(queue.submit([released = released_, &started] {
        started.set_value();
        released.wait();
      }));
      running.wait();
    }
  }
  ~QueueBlocker() { release(); }
  QueueBlocker(const QueueBlocker&) = delete;
  QueueBlocker& operator=(const QueueBlocker&) = delete;
  void release() {
    if (!done_) release_.set_value();
    done_ = true;
  }

 private:
  std::promise<void> release_;
  std::shared_future<void> released_ = release_.get_future().share();
  bool done_ = false;
};

}  // namespace motion::server
