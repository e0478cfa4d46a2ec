#include "server/stream_registry.h"

#include <algorithm>

namespace motion::server {

StreamRegistry::StreamRegistry(uint32_t max_streams, std::chrono::milliseconds idle_timeout)
    : max_streams_(max_streams),
      idle_timeout_(idle_timeout),
      watchdog_([this](std::stop_token stop) { watch(stop); }) {}

StreamRegistry::~StreamRegistry() {
  watchdog_.request_stop();
  wake_.notify_all();
}

StreamRegistry::Admission StreamRegistry::add(Stream* stream) {
  std::lock_guard lock(mutex_);
  if (shutting_down_) return Admission::kShuttingDown;
  if (streams_.size() >= max_streams_) return Admission::kFull;
  streams_.insert(stream);
  return Admission::kAdmitted;
}

void StreamRegistry::remove(Stream* stream) {
  std::lock_guard lock(mutex_);
  streams_.erase(stream);
}

void StreamRegistry::shutdown() {
  std::lock_guard lock(mutex_);
  shutting_down_ = true;
  for (Stream* s : streams_) s->shutdown();
}

std::size_t StreamRegistry::open() const {
  std::lock_guard lock(mutex_);
  return streams_.size();
}

// Checks every open stream a few times per idle timeout (at least every 100 ms).
void StreamRegistry::watch(std::stop_token stop) {
  const auto period = std::clamp<std::chrono::milliseconds>(idle_timeout_ / 4, std::chrono::milliseconds(1),
                                                            std::chrono::milliseconds(100));
  std::unique_lock lock(mutex_);
  while (!stop.stop_requested()) {
    wake_.wait_for(lock, stop, period, [] { return false; });
    const auto now = std::chrono::steady_clock::now();
    for (Stream* s : streams_) {
      if (now - s->last_activity() > idle_timeout_) s->idle_timeout();
      s->tick(now);
    }
  }
}

}  // namespace motion::server
