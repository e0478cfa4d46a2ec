// RequestQueue: the bounded queue between gRPC's callback threads and the
// engine. A callback handler submits its work and returns at once; a fixed
// set of worker threads runs the work in arrival order. When `capacity`
// requests are already waiting, submit refuses (the caller answers
// RESOURCE_EXHAUSTED), so a flood of requests costs a refusal each instead of
// unbounded memory, and gRPC's own threads never run the engine: health
// checks, ListModels and new calls stay responsive however long the queue is.
// The price is a thread hand-off per request (measured in docs/benchmarks.md;
// motiond --inline-requests skips the queue).
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace motion::server {

class RequestQueue {
 public:
  // workers >= 1 threads; capacity >= 1 requests waiting (not counting the running ones).
  RequestQueue(int workers, std::size_t capacity);
  ~RequestQueue();  // runs what is queued, then joins the workers
  RequestQueue(const RequestQueue&) = delete;
  RequestQueue& operator=(const RequestQueue&) = delete;

  // False (and `work` is dropped) when the queue is full or closing.
  bool submit(std::function<void()> work);

  std::size_t waiting() const;
  int workers() const { return static_cast<int>(threads_.size()); }
  std::size_t capacity() const { return capacity_; }

 private:
  void run();
  bool pop(std::function<void()>& work);  // under mutex_: the oldest waiting work, if any

  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<std::function<void()>> queue_;
  bool closing_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace motion::server
