// The open ClassifyStream calls: admission against --max-streams, a
// watchdog (a thread that ends streams without a chunk for the idle timeout
// and gives every stream a periodic tick) and shutdown (every open stream is
// told to end; new ones are refused).
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <set>
#include <stop_token>
#include <thread>

namespace motion::server {

class StreamRegistry {
 public:
  // What the registry can ask of an open stream; called with the registry's lock held.
  class Stream {
   public:
    virtual ~Stream() = default;
    virtual std::chrono::steady_clock::time_point last_activity() const = 0;
    virtual void idle_timeout() = 0;  // no chunk for the idle timeout: end the stream
    virtual void shutdown() = 0;      // the server is stopping: end the stream
    // Every check period (a few times per idle timeout, at least every 100 ms).
    virtual void tick(std::chrono::steady_clock::time_point) {}
  };

  enum class Admission { kAdmitted, kFull, kShuttingDown };

  StreamRegistry(uint32_t max_streams, std::chrono::milliseconds idle_timeout);
  ~StreamRegistry();
  StreamRegistry(const StreamRegistry&) = delete;
  StreamRegistry& operator=(const StreamRegistry&) = delete;

  Admission add(Stream* stream);
  void remove(Stream* stream);  // a stream not registered is ignored
  void shutdown();
  std::size_t open() const;
  uint32_t max_streams() const { return max_streams_; }
  std::chrono::milliseconds idle_timeout() const { return idle_timeout_; }

 private:
  void watch(std::stop_token stop);

  const uint32_t max_streams_;
  const std::chrono::milliseconds idle_timeout_;
  mutable std::mutex mutex_;
  std::condition_variable_any wake_;
  std::set<Stream*> streams_;
  bool shutting_down_ = false;
  std::jthread watchdog_;  // last: it uses the members above
};

}  // namespace motion::server
