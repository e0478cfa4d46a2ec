// RequestQueue: the bounded queue between gRPC's callback threads and the
// engine. A callback handler submits its work and returns at once; a fixed
// set of worker threads runs the work in arrival order. When `capacity`
// requests are already waiting, submit refuses (the caller answers
// RESOURCE_EXHAUSTED), so a flood of requests costs a refusal each instead of
// unbounded memory, and gRPC's own threads never run the engine: health
// checks, ListModels and new calls stay responsive however long the queue is.
// A byte budget bounds memory too: each request counts its size from submit
// until its work has run, and a request that would take the bytes in flight
// past the budget is refused (one request is always admitted when nothing
// else is in flight, so a budget below one message cannot lock the queue).
// The price is a thread hand-off per request (measured in docs/benchmarks.md;
// motiond --inline-requests skips the queue), except for the work a worker
// runs itself with run_one (a worker holding a batch open takes the waiting
// calls so).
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
  enum class Refusal { kNone, kFull, kBytes, kClosing };

  // workers >= 1 threads; capacity >= 1 requests waiting (not counting the running ones);
  // byte_budget: bytes of requests waiting or running (0: unbounded).
  RequestQueue(int workers, std::size_t capacity, std::size_t byte_budget = 0);
  ~RequestQueue();  // runs what is queued, then joins the workers
  RequestQueue(const RequestQueue&) = delete;
  RequestQueue& operator=(const RequestQueue&) = delete;

  // False (and `work` is dropped) when the queue is full, over its byte budget with
  // `bytes` more, or closing; *why (when given) says which.
  bool submit(std::function<void()> work, std::size_t bytes = 0, Refusal* why = nullptr);

  // Runs the oldest waiting work on the calling thread (a worker that waits for
  // more requests does the next itself instead of waking another); false when
  // none waits.
  bool run_one();

  std::size_t waiting() const;
  std::size_t bytes_in_flight() const;
  std::size_t byte_budget() const { return byte_budget_; }
  int workers() const { return static_cast<int>(threads_.size()); }
  std::size_t capacity() const { return capacity_; }

 private:
  void serve();  // a worker thread's loop
  struct Item {
    std::function<void()> work;
    std::size_t bytes = 0;
  };
  bool pop(Item& item);  // under mutex_: the oldest waiting work, if any
  void run(Item& item);  // runs it and releases its bytes

  const std::size_t capacity_;
  const std::size_t byte_budget_;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<Item> queue_;
  std::size_t bytes_in_flight_ = 0;  // waiting and running
  bool closing_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace motion::server
