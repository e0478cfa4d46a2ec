#include "server/classify_stream.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "core/mocap/invalid_trial.h"
#include "core/mocap/naming/markers.h"
#include "core/parallel/thread_pool.h"
#include "server/client_text.h"
#include "server/convert.h"
#include "server/request_error.h"
#include "server/status_code_name.h"

namespace motion::server {
namespace {

constexpr double kDefaultEstimateIntervalS = 0.25;
constexpr double kMinEstimateIntervalS = 0.05;
constexpr double kMaxEstimateIntervalS = 60;

int64_t nanoseconds(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
}

PointSet parse_point_set_or_refuse(const std::string& name, const std::string& field) {
  try {
    return parse_point_set(name);
  } catch (const std::invalid_argument&) {
    throw invalid_argument(field + ": '" + client_text(name) +
                           "' is not a point set (markers, kinect-v2, mediapipe-pose)");
  }
}

// Why a carry's frames cannot be classified, or "" when they can (the exceptions Classify maps to statuses).
template <class Body>
std::string classification_error(Body&& body) {
  try {
    body();
  } catch (const RejectedTrial& e) {
    return e.what();
  } catch (const NoMotionError& e) {
    return e.what();
  } catch (const InvalidTrial& e) {
    return e.what();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

ClassifyStreamReactor::ClassifyStreamReactor(grpc::CallbackServerContext* context, StreamServices services,
                                             uint64_t request_id)
    : context_(context), services_(services), id_(request_id), last_activity_ns_(nanoseconds(Clock::now())) {
  services_.metrics.started("ClassifyStream", "bidi_stream");
  std::lock_guard lock(mutex_);
  switch (services_.registry.add(this)) {
    case StreamRegistry::Admission::kAdmitted:
      registered_ = true;
      services_.metrics.open_streams().Increment();
      StartRead(&request_);
      return;
    case StreamRegistry::Admission::kFull:
      finish(grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                          "server saturated: " + std::to_string(services_.registry.max_streams()) +
                              " streams open (the limit, --max-streams); retry later"));
      return;
    case StreamRegistry::Admission::kShuttingDown:
      finish(grpc::Status(grpc::StatusCode::UNAVAILABLE, "server shutting down"));
      return;
  }
}

void ClassifyStreamReactor::OnReadDone(bool ok) {
  const Clock::time_point received = Clock::now();
  std::lock_guard lock(mutex_);
  last_activity_ns_ = nanoseconds(received);
  if (finishing_) return write_next();
  if (!ok) {  // the client closed its side (or the call was cancelled: OnCancel finishes it)
    if (context_->IsCancelled()) return finish(grpc::Status(grpc::StatusCode::CANCELLED, "cancelled by the client"));
    if (!detector_) return finish(grpc::Status::OK);
    if (!submit([this, received] { run_end(received); })) {
      finish(grpc::Status(grpc::StatusCode::UNAVAILABLE, "server shutting down"));
    }
    return;
  }
  if (!submit([this, received] { run_chunk(received); })) {
    finish(grpc::Status(grpc::StatusCode::UNAVAILABLE, "server shutting down"));
  }
}

bool ClassifyStreamReactor::submit(std::function<void()> work) {
  ++jobs_;
  if (services_.workers.submit(std::move(work))) return true;
  --jobs_;
  return false;
}

void ClassifyStreamReactor::job_done() {
  --jobs_;
  last_activity_ns_ = nanoseconds(Clock::now());  // the wait was ours, not the client's
  write_next();
}

bool ClassifyStreamReactor::stopping() {
  std::lock_guard lock(mutex_);
  return finishing_;
}

void ClassifyStreamReactor::run_chunk(Clock::time_point received) {
  grpc::Status status;
  try {
    take_chunk(received);
  } catch (const RequestError& e) {
    status = e.status();
  } catch (const CarryBufferFull& e) {
    status = grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                          "chunk[" + std::to_string(chunks_) + "]: " + e.what() + ", --stream-buffer-frames");
  } catch (const std::exception& e) {
    spdlog::error("rpc id={} method=ClassifyStream internal error: {}", id_, e.what());
    status = grpc::Status(grpc::StatusCode::INTERNAL, "internal error (request id " + std::to_string(id_) +
                                                          "); the server log has the details under this id");
  }
  std::lock_guard lock(mutex_);
  if (!status.ok()) finish(status);
  if (!finishing_) {
    ++chunks_;
    StartRead(&request_);
  }
  job_done();
}

void ClassifyStreamReactor::run_end(Clock::time_point received) {
  {
    const SerialRegion serial;
    send_events(detector_->finish(), received);
  }
  std::lock_guard lock(mutex_);
  finish(grpc::Status::OK);
  job_done();
}

// The chunk in request_ (index chunks_) through the detector, a slice at a time; its events queued.
void ClassifyStreamReactor::take_chunk(Clock::time_point received) {
  const std::string field = "chunk[" + std::to_string(chunks_) + "]";
  if (chunks_ == 0) {
    start_stream(request_);
  } else {
    check_later_chunk(request_, field);
  }
  const v1::Sequence& sequence = request_.sequence();
  if (chunks_ == 0 && sequence.timestamps_s_size() != 0) {
    IrregularSamplingOptions sampling;
    sampling.max_frames = static_cast<int64_t>(services_.limits.max_frames);
    resampler_.emplace(header_.marker_names, header_.frame_rate_hz, sampling);
  }
  if (resampler_ && sequence.timestamps_s_size() != static_cast<int>(sequence.frames())) {
    throw invalid_argument(field + ".sequence.timestamps_s: " + std::to_string(sequence.timestamps_s_size()) +
                           " times for " + std::to_string(sequence.frames()) +
                           " frames (the stream's first chunk had times: every chunk gives one per frame)");
  }
  if (!resampler_ && sequence.timestamps_s_size() != 0) {
    throw invalid_argument(field +
                           ".sequence.timestamps_s: the stream's first chunk had no times (set them from "
                           "the first chunk on, or in none)");
  }
  if (sequence.has_file()) {
    throw invalid_argument(field + ".sequence.file: not taken by ClassifyStream (send frames; Classify reads files)");
  }
  const SerialRegion serial;
  uint64_t first = 0;
  do {
    const Trial slice = to_stream_chunk(sequence, field + ".sequence", services_.limits, header_, first,
                                        static_cast<uint64_t>(kChunkSliceFrames));
    if (slice.frames == 0) return;
    const Trial nominal = resampler_ ? resampled(sequence, slice, first, field) : slice;
    send_events(detector_->push(canonical_chunk(nominal, field)), received);
    first += static_cast<uint64_t>(slice.frames);
  } while (first < sequence.frames() && !stopping());
}

// A slice of the stream's frames on the canonical 16: markers renamed, or a tracker's joints repaired
// (swaps, jumps that stay: tracker_repair.h, its state carried from slice to slice) and made virtual markers.
Trial ClassifyStreamReactor::canonical_chunk(const Trial& nominal, const std::string& field) {
  if (point_set_ == PointSet::kMarkers) return map_to_canonical_markers(nominal, aliases_).trial;
  try {
    return canonical_from_joints(nominal, point_set_, *repair_);
  } catch (const std::invalid_argument& e) {
    throw invalid_argument(field + ".sequence." + e.what());
  }
}

// The slice of a timed chunk's frames from `first`, at the stream's nominal rate.
Trial ClassifyStreamReactor::resampled(const v1::Sequence& sequence, const Trial& slice, uint64_t first,
                                       const std::string& field) {
  const auto begin = sequence.timestamps_s().begin() + static_cast<std::ptrdiff_t>(first);
  const std::vector<double> times(begin, begin + slice.frames);
  try {
    return resampler_->push(slice, times, static_cast<int64_t>(first));
  } catch (const std::invalid_argument& e) {
    throw invalid_argument(field + ".sequence." + e.what());
  }
}

// The header as the canonical 16 when the stream is a tracker's (its joints become virtual markers).
Trial ClassifyStreamReactor::canonical_header() const {
  if (point_set_ == PointSet::kMarkers) return header_;
  return canonical_from_joints(header_, point_set_, aliases_);
}

void ClassifyStreamReactor::start_stream(const v1::ClassifyStreamRequest& first) {
  const std::string field = "chunk[0]";
  header_ = to_stream_header(first.sequence(), field + ".sequence", services_.limits);
  point_set_ = parse_point_set_or_refuse(first.sequence().point_set(), field + ".sequence.point_set");
  served_ = served_classifiers(services_.models, first.tasks(), {}, field + ".tasks", point_set_);
  aliases_ = overlay_marker_aliases(services_.server_aliases, first.marker_aliases(), field + ".marker_aliases");
  if (point_set_ != PointSet::kMarkers) {
    try {
      // The names: every point known, BOWL there.
      repair_.emplace(point_set_, tracker_point_columns(header_, point_set_, aliases_));
    } catch (const std::invalid_argument& e) {
      throw invalid_argument(field + ".sequence." + e.what());
    }
  }
  try {
    const MarkerMappingReport report = map_to_canonical_markers(canonical_header(), aliases_).report;
    if (report.sources.back().empty()) {
      throw invalid_argument(field + ".sequence.marker_names: no marker maps onto BOWL (the carry is found from it)");
    }
  } catch (const std::invalid_argument& e) {
    throw invalid_argument(field + ".sequence.marker_names: " + e.what());
  }
  OnlineCarryOptions options;
  options.window = served_.front()->model->preprocessing.window;  // the motion window the model was trained with
  if (point_set_ != PointSet::kMarkers) options.window = detected_bowl_window(options.window);  // a detector's bowl
  options.max_buffer_frames = services_.buffer_frames;
  const double interval = first.estimate_interval_s();
  if (interval != 0) {
    if (!std::isfinite(interval) || interval < kMinEstimateIntervalS || interval > kMaxEstimateIntervalS) {
      throw invalid_argument(field + ".estimate_interval_s: must be 0 (0.25 s) or in [0.05, 60] s (got " +
                             number_text(interval) + ")");
    }
    options.estimate_interval_s = interval;
  } else {
    options.estimate_interval_s = kDefaultEstimateIntervalS;
  }
  detector_.emplace(header_.frame_rate_hz, options);
}

void ClassifyStreamReactor::check_later_chunk(const v1::ClassifyStreamRequest& chunk, const std::string& field) const {
  const v1::Sequence& s = chunk.sequence();
  if (s.marker_names_size() != 0) {
    throw invalid_argument(field + ".sequence.marker_names: only the first message names the markers");
  }
  if (s.frame_rate_hz() != 0 && s.frame_rate_hz() != header_.frame_rate_hz) {
    throw invalid_argument(field + ".sequence.frame_rate_hz: " + number_text(s.frame_rate_hz()) +
                           " differs from the stream's " + number_text(header_.frame_rate_hz) +
                           " Hz (later chunks: 0 or the same)");
  }
  if (!s.point_set().empty()) throw invalid_argument(field + ".sequence.point_set: only the first message sets it");
  if (chunk.tasks_size() != 0) throw invalid_argument(field + ".tasks: only the first message names the tasks");
  if (!chunk.marker_aliases().empty()) {
    throw invalid_argument(field + ".marker_aliases: only the first message has marker aliases");
  }
  if (chunk.estimate_interval_s() != 0) {
    throw invalid_argument(field + ".estimate_interval_s: only the first message sets it");
  }
}

void ClassifyStreamReactor::send_events(const std::vector<CarryEvent>& events, Clock::time_point received) {
  const double rate = header_.frame_rate_hz;
  for (const CarryEvent& e : events) {
    Outgoing out;
    switch (e.kind) {
      case CarryEvent::Kind::kStarted: {
        v1::CarryStarted* s = out.event.mutable_carry_started();
        s->set_carry_index(e.carry_index);
        s->set_start_s(static_cast<double>(e.first_frame) / rate);
        break;
      }
      case CarryEvent::Kind::kEstimate: {
        v1::CarryEstimate* s = out.event.mutable_estimate();
        const std::string why =
            classification_error([&] { classify_raw_trial(e.frames, served_, {}, s->mutable_results()); });
        if (!why.empty()) continue;  // too little seen yet: no estimate
        s->set_carry_index(e.carry_index);
        s->set_start_s(static_cast<double>(e.first_frame) / rate);
        s->set_seen_s(static_cast<double>(e.decided_at_frame) / rate);
        break;
      }
      case CarryEvent::Kind::kFinished:
        out.event = finished_event(e);
        out.completed_at = received;
        break;
    }
    queue(std::move(out));
  }
}

v1::ClassifyStreamEvent ClassifyStreamReactor::finished_event(const CarryEvent& e) {
  const double rate = header_.frame_rate_hz;
  v1::ClassifyStreamEvent event;
  v1::CarryFinished* f = event.mutable_carry_finished();
  f->set_carry_index(e.carry_index);
  f->set_start_s(static_cast<double>(e.first_frame) / rate);
  f->set_end_s(static_cast<double>(e.last_frame) / rate);
  f->set_classified_from_s(static_cast<double>(e.frames_first) / rate);
  f->set_classified_to_s(static_cast<double>(e.decided_at_frame) / rate);
  const std::string why =
      classification_error([&] { classify_raw_trial(e.frames, served_, {}, f->mutable_results()); });
  if (!why.empty()) {
    f->clear_results();
    f->set_error(why);
  }
  ++carries_;
  services_.metrics.carry_detected();
  for (const auto& c : served_) services_.metrics.model_request(c->name, c->version);
  return event;
}

void ClassifyStreamReactor::queue(Outgoing outgoing) {
  std::lock_guard lock(mutex_);
  if (finishing_) return;
  const std::size_t bytes = outgoing.event.ByteSizeLong();
  if (unsent_bytes_ + bytes > services_.max_unsent_event_bytes) {
    outgoing_.clear();
    return finish(grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                               "the client left " + std::to_string(unsent_bytes_) + " bytes of events unread; " +
                                   std::to_string(services_.max_unsent_event_bytes) +
                                   " bytes is the limit of a stream's unsent events (read them as they come)"));
  }
  unsent_bytes_ += bytes;
  outgoing_.push_back(std::move(outgoing));
  write_next();
}

void ClassifyStreamReactor::write_next() {
  if (writing_ || finish_called_) return;
  if (outgoing_.empty()) {
    if (finishing_ && jobs_ == 0) {
      finish_called_ = true;
      Finish(status_);
    }
    return;
  }
  current_ = std::move(outgoing_.front());
  outgoing_.pop_front();
  if (current_.completed_at) {
    services_.metrics.final_result_latency(
        std::chrono::duration<double>(Clock::now() - *current_.completed_at).count());
  }
  writing_ = true;
  StartWrite(&current_.event);
}

void ClassifyStreamReactor::OnWriteDone(bool ok) {
  std::lock_guard lock(mutex_);
  writing_ = false;
  unsent_bytes_ -= std::min(unsent_bytes_, current_.event.ByteSizeLong());
  if (!ok) {  // the call is over for gRPC (cancelled, or the client went away)
    outgoing_.clear();
    unsent_bytes_ = 0;
    if (!finishing_) {
      finishing_ = true;
      status_ = grpc::Status(grpc::StatusCode::CANCELLED, "the client went away");
    }
  }
  write_next();
}

void ClassifyStreamReactor::finish(const grpc::Status& status) {
  if (finishing_) return;
  finishing_ = true;
  finish_asked_at_ = Clock::now();
  status_ = status;
  write_next();
}

void ClassifyStreamReactor::OnCancel() {
  std::lock_guard lock(mutex_);
  outgoing_.clear();
  unsent_bytes_ = writing_ ? current_.event.ByteSizeLong() : 0;
  finish(grpc::Status(grpc::StatusCode::CANCELLED, "cancelled by the client"));
}

void ClassifyStreamReactor::OnDone() {
  const double seconds = std::chrono::duration<double>(Clock::now() - opened_).count();
  const char* code = status_code_name(status_.error_code());
  services_.metrics.handled("ClassifyStream", "bidi_stream", code, seconds);
  if (registered_) services_.metrics.open_streams().Decrement();
  services_.registry.remove(this);  // after the metrics: a stream the registry no longer counts is counted done
  if (status_.ok()) {
    spdlog::info("rpc id={} method=ClassifyStream status={} latency_ms={:.3f} chunks={} carries={} peer={}", id_, code,
                 seconds * 1e3, chunks_, carries_, context_->peer());
  } else {
    spdlog::warn("rpc id={} method=ClassifyStream status={} latency_ms={:.3f} chunks={} carries={} peer={} error='{}'",
                 id_, code, seconds * 1e3, chunks_, carries_, context_->peer(), status_.error_message());
  }
  delete this;
}

std::chrono::steady_clock::time_point ClassifyStreamReactor::last_activity() const {
  return Clock::time_point(std::chrono::nanoseconds(last_activity_ns_.load()));
}

void ClassifyStreamReactor::idle_timeout() {
  std::lock_guard lock(mutex_);
  if (jobs_ > 0) return;  // the server is still on the last chunk
  const auto ms = services_.registry.idle_timeout().count();
  finish(grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED,
                      "no chunk for " + std::to_string(ms) + " ms (the limit, --stream-idle-timeout)"));
}

void ClassifyStreamReactor::shutdown() {
  std::lock_guard lock(mutex_);
  finish(grpc::Status(grpc::StatusCode::UNAVAILABLE, "server shutting down; the stream ends"));
}

// A stream that should have ended but whose write the client does not take
// is cancelled (from a worker: never under the registry's lock).
void ClassifyStreamReactor::tick(Clock::time_point now) {
  std::lock_guard lock(mutex_);
  if (!finishing_ || !writing_ || cancel_sent_ || now - finish_asked_at_ < services_.write_grace) return;
  cancel_sent_ = true;
  spdlog::warn(
      "rpc id={} method=ClassifyStream: the client has not taken a write for {} ms after the stream "
      "ended ({}); cancelling it",
      id_, services_.write_grace.count(), status_.error_message());
  submit([this] {
    context_->TryCancel();
    std::lock_guard lock(mutex_);
    job_done();
  });
}

}  // namespace motion::server
