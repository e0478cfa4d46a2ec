// ClassifyStream: one call's reactor (gRPC's callback API). The first chunk
// fixes the stream (rate, marker names mapped to the canonical 16, tasks
// with one snapshot of their classifiers, the estimate interval); every chunk
// goes through the online carry detector (core/mocap/preprocessing/online_carry_detector.h),
// whose events become CarryStarted / CarryEstimate / CarryFinished with the
// results of classify_raw_trial (what Classify runs) on the carry's frames.
// Events are written one at a time, in order; the call ends after the last
// one with OK (the client closed its side), INVALID_ARGUMENT naming the
// chunk, RESOURCE_EXHAUSTED (too many streams, a carry over the buffer, a
// client that leaves more than max_unsent_event_bytes of events unread),
// DEADLINE_EXCEEDED (idle), UNAVAILABLE (shutdown) or CANCELLED.
//
// Bounded work: a chunk's frames go to the detector in slices of
// kChunkSliceFrames (so converting a chunk never needs more than a slice's
// memory, and one push yields at most one estimate: the detector's rule),
// on the stream workers (a RequestQueue), never on gRPC's callback threads;
// the next chunk is read only when the last one is done. A stream that has
// to end (an error, the idle timeout, shutdown) while a write waits for a
// client that does not read is cancelled write_grace later.
#pragma once

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>

#include "core/mocap/naming/marker_mapping.h"
#include "core/mocap/naming/point_sets.h"
#include "core/mocap/naming/tracker_repair.h"
#include "core/mocap/preprocessing/online_carry_detector.h"
#include "core/mocap/preprocessing/stream_resampler.h"
#include "motion/v1/motion.grpc.pb.h"
#include "server/limits.h"
#include "server/metrics.h"
#include "server/model_registry.h"
#include "server/request_queue.h"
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
  int64_t buffer_frames;               // --stream-buffer-frames
  RequestQueue& workers;               // runs the streams' chunks
  std::size_t max_unsent_event_bytes;  // events queued for a client that does not read
  std::chrono::milliseconds write_grace;
};

inline constexpr int64_t kChunkSliceFrames = 4096;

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
  void tick(std::chrono::steady_clock::time_point now) override;

 private:
  using Clock = std::chrono::steady_clock;
  struct Outgoing {
    v1::ClassifyStreamEvent event;
    std::optional<Clock::time_point> completed_at;  // a final result: when its completing chunk arrived
  };

  // On a stream worker: the chunk in request_ (or the end of the stream), then the next read.
  void run_chunk(Clock::time_point received);
  void run_end(Clock::time_point received);
  bool submit(std::function<void()> work);  // under mutex_; false: the workers are closing
  void job_done();                          // under mutex_
  bool stopping();
  void take_chunk(Clock::time_point received);
  void start_stream(const v1::ClassifyStreamRequest& first);
  void check_later_chunk(const v1::ClassifyStreamRequest& chunk, const std::string& field) const;
  Trial canonical_header() const;
  Trial canonical_chunk(const Trial& nominal, const std::string& field);
  Trial resampled(const v1::Sequence& sequence, const Trial& slice, uint64_t first, const std::string& field);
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
  PointSet point_set_ = PointSet::kMarkers;
  ServedClassifiers served_;
  std::optional<OnlineCarryDetector> detector_;
  // With timestamps_s in the first chunk, every chunk carries them and its
  // frames are resampled to the nominal rate before the detector.
  std::optional<StreamResampler> resampler_;
  // A tracker stream's joint repair, carried from chunk to chunk.
  std::optional<TrackerRepair> repair_;
  std::deque<Outgoing> outgoing_;
  Outgoing current_;
  std::size_t unsent_bytes_ = 0;  // of outgoing_ and current_
  int jobs_ = 0;                  // worker jobs in flight; Finish waits for them
  bool registered_ = false;
  bool writing_ = false;
  bool finishing_ = false;
  bool finish_called_ = false;
  bool cancel_sent_ = false;
  Clock::time_point finish_asked_at_;
  grpc::Status status_;
};

}  // namespace motion::server
