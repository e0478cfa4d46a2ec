// ClassifyStream: one call's reactor (gRPC's callback API). The first chunk
// fixes the stream (rate, marker names mapped to the canonical 16, tasks
// with one snapshot of their classifiers, the estimate interval); every chunk
// goes through the online carry detector (core/mocap/online_carry_detector.h),
// whose events become CarryStarted / CarryEstimate / CarryFinished with the
// results of classify_raw_trial (what Classify runs) on the carry's frames.
// Events are written one at a time, in order; the call ends after the last
// one with OK (the client closed its side), INVALID_ARGUMENT naming the
// chunk, RESOURCE_EXHAUSTED (too many streams, a carry over the buffer),
// DEADLINE_EXCEEDED (idle), UNAVAILABLE (shutdown) or CANCELLED.
#pragma once

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>

#include "core/mocap/marker_mapping.h"
#include "core/mocap/online_carry_detector.h"
#include "motion/v1/motion.grpc.pb.h"
#include "server/limits.h"
#include "server/metrics.h"
#include "server/model_registry.h"
#include "server/stream_registry.h"
#include "server/trial_classification.h"

namespace motion::server {

// What a stream uses of the service; all outlive the call.
struct StreamServices {
  const ModelRegistry& models;
  ServerMetrics& metrics;
  StreamRegistry& registry;
  const Limits& limits;
  const MarkerAliases& server_aliases;
  int64_t buffer_frames;  // --stream-buffer-frames
};

class ClassifyStreamReactor final : public grpc::ServerBidiReactor<v1::ClassifyStreamRequest, v1::ClassifyStreamEvent>,
                                    public StreamRegistry::Stream {
 public:
  // Registers with services.registry (or finishes at once when refused) and starts reading.
  ClassifyStreamReactor(grpc::CallbackServerContext* context, StreamServices services, uint64_t request_id);

  void OnReadDone(bool ok) override;
  void OnWriteDone(bool ok) override;
  void OnCancel() override;
  void OnDone() override;

  std::chrono::steady_clock::time_point last_activity() const override;
  void idle_timeout() override;
  void shutdown() override;

 private:
  using Clock = std::chrono::steady_clock;
  struct Outgoing {
    v1::ClassifyStreamEvent event;
    std::optional<Clock::time_point> completed_at;  // a final result: when its completing chunk arrived
  };

  void take_chunk(Clock::time_point received);
  void start_stream(const v1::ClassifyStreamRequest& first);
  void check_later_chunk(const v1::ClassifyStreamRequest& chunk, const std::string& field) const;
  void send_events(const std::vector<CarryEvent>& events, Clock::time_point received);
  v1::ClassifyStreamEvent finished_event(const CarryEvent& e);
  void queue(Outgoing outgoing);
  void write_next();
  void finish(const grpc::Status& status);

  grpc::CallbackServerContext* context_;
  StreamServices services_;
  const uint64_t id_;
  const Clock::time_point opened_ = Clock::now();
  std::atomic<int64_t> last_activity_ns_;
  std::recursive_mutex mutex_;
  v1::ClassifyStreamRequest request_;
  uint32_t chunks_ = 0;
  uint32_t carries_ = 0;
  Trial header_;  // the stream's rate and raw marker names (no frames)
  MarkerAliases aliases_;
  ServedClassifiers served_;
  std::optional<OnlineCarryDetector> detector_;
  std::deque<Outgoing> outgoing_;
  Outgoing current_;
  bool registered_ = false;
  bool writing_ = false;
  bool finishing_ = false;
  bool finish_called_ = false;
  grpc::Status status_;
};

}  // namespace motion::server
