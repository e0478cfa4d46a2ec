// Online carry detection with the motion window's rules (online_carry_detector.h).
#include "core/mocap/preprocessing/online_carry_detector.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace motion {
namespace {

constexpr int64_t kBowl = kMarkerCount - 1;
constexpr int64_t kUnbounded = std::numeric_limits<int64_t>::max() / 4;  // no end of the stream yet

int64_t seconds_to_frames(double s, double rate) { return std::max<int64_t>(1, std::llround(s * rate)); }

}  // namespace

MotionWindowOptions detected_bowl_window(MotionWindowOptions window) {
  window.position_smoothing_s = std::max(window.position_smoothing_s, kDetectedBowlSpanS);
  window.derivative_span_s = std::max(window.derivative_span_s, kDetectedBowlSpanS);
  return window;
}

OnlineCarryDetector::OnlineCarryDetector(double rate_hz, OnlineCarryOptions options)
    : rate_(rate_hz),
      options_(std::move(options)),
      filter_(speed_filter(options_.window, rate_hz)),
      segmenter_(options_.window),
      pre_roll_frames_(0),
      estimate_frames_(0) {
  if (!(rate_hz > 0) || !std::isfinite(rate_hz)) throw std::invalid_argument("online carry detector: rate must be > 0");
  check_speed_thresholds(options_.window);
  if (!(options_.estimate_interval_s > 0)) throw std::invalid_argument("estimate_interval_s must be > 0");
  if (!(options_.pre_roll_s >= 0)) throw std::invalid_argument("pre_roll_s must be >= 0");
  if (options_.max_buffer_frames < 1) throw std::invalid_argument("max_buffer_frames must be >= 1");
  pre_roll_frames_ = std::llround(options_.pre_roll_s * rate_hz);
  estimate_frames_ = seconds_to_frames(options_.estimate_interval_s, rate_hz);
}

std::vector<CarryEvent> OnlineCarryDetector::push(const Trial& chunk) {
  if (finished_) throw std::logic_error("online carry detector: push after finish");
  if (chunk.markers() != kMarkerCount)
    throw std::invalid_argument("online carry detector: needs the canonical markers");
  std::vector<CarryEvent> out;
  for (int64_t f = 0; f < chunk.frames; ++f) {
    append(&chunk.positions[static_cast<std::size_t>(f * kMarkerCount * 3)]);
    process_speed(kUnbounded, out);
    trim();
    if (static_cast<int64_t>(buffer_.size()) > options_.max_buffer_frames) {
      throw CarryBufferFull("the carry from frame " + std::to_string(carry_ ? carry_->span.first : buffer_base_) +
                            " with its pre-roll needs more than " + std::to_string(options_.max_buffer_frames) +
                            " buffered frames (the limit)");
    }
  }
  if (pending_estimate_) {  // the carry is still open: the buffer holds its frames
    add_frames(*pending_estimate_);
    out.push_back(std::move(*pending_estimate_));
    pending_estimate_.reset();
  }
  return out;
}

std::vector<CarryEvent> OnlineCarryDetector::finish() {
  std::vector<CarryEvent> out;
  if (finished_) return out;
  finished_ = true;
  process_speed(received_, out);
  update_carry(received_ - 1, segmenter_.flush(), out);
  close_carry(out);
  return out;
}

void OnlineCarryDetector::append(const double* frame) {
  Frame copy;
  std::copy(frame, frame + copy.size(), copy.begin());
  buffer_.push_back(copy);
  const double* bowl = frame + kBowl * 3;
  if (std::isfinite(bowl[0]) && std::isfinite(bowl[1]) && std::isfinite(bowl[2])) {
    const std::array<double, 3> sample{bowl[0], bowl[1], bowl[2]};
    // The first sample is held back over the frames before it (still: speed 0), as the offline window does.
    if (!last_bowl_) std::fill(bowl_.begin(), bowl_.end(), sample);
    last_bowl_ = sample;
  }
  bowl_.push_back(last_bowl_.value_or(std::array<double, 3>{0, 0, 0}));
  ++received_;
}

// The speeds of every frame whose filter reaches only received frames (all of
// them when frames_known is the stream's length).
void OnlineCarryDetector::process_speed(int64_t frames_known, std::vector<CarryEvent>& out) {
  const auto position = [this](int64_t g) { return bowl_[static_cast<std::size_t>(g - bowl_base_)]; };
  while (next_speed_ < received_ && (frames_known < kUnbounded || next_speed_ + filter_.lookahead() < received_)) {
    const int64_t s = next_speed_++;
    const double speed = filtered_speed(position, s, frames_known, filter_);
    update_carry(s, segmenter_.feed(speed), out);
  }
}

// After the speed of frame s: extends, starts, estimates or closes the carry in progress.
void OnlineCarryDetector::update_carry(int64_t s, const std::optional<MotionSegment>& ended,
                                       std::vector<CarryEvent>& out) {
  std::optional<MotionSegment> moving = ended;
  if (!moving && segmenter_.in_run() && segmenter_.run_confirmed()) moving = MotionSegment{segmenter_.run_first(), s};
  const MotionWindowOptions& w = options_.window;
  if (moving) {
    if (carry_ && !within_merge_gap(carry_->span.last, moving->first, rate_, w)) close_carry(out);
    if (carry_) {
      carry_->span.last = std::max(carry_->span.last, moving->last);
    } else {
      carry_ = Carry{*moving, next_index_, false, 0};
    }
  }
  if (!carry_) return;
  if (!carry_->started && long_enough(carry_->span, rate_, w)) {
    carry_->started = true;
    carry_->index = next_index_++;
    carry_->next_estimate_frame = carry_->span.first + estimate_frames_;
    out.push_back(event(CarryEvent::Kind::kStarted, false));
  }
  if (carry_->started && s >= carry_->next_estimate_frame && s <= carry_->span.last) {
    pending_estimate_ = event(CarryEvent::Kind::kEstimate, false);
    carry_->next_estimate_frame =
        carry_->span.first + ((s - carry_->span.first) / estimate_frames_ + 1) * estimate_frames_;
  }
  // A later segment starts at the run in progress or after s; once that is past the merge gap, the carry is over.
  const int64_t earliest_next = segmenter_.in_run() ? segmenter_.run_first() : s + 1;
  if (!within_merge_gap(carry_->span.last, earliest_next, rate_, w)) close_carry(out);
}

void OnlineCarryDetector::close_carry(std::vector<CarryEvent>& out) {
  if (!carry_) return;
  pending_estimate_.reset();  // the finished event supersedes it
  if (!carry_->started && long_enough(carry_->span, rate_, options_.window)) {
    carry_->started = true;
    carry_->index = next_index_++;
    out.push_back(event(CarryEvent::Kind::kStarted, false));
  }
  if (carry_->started) {
    out.push_back(event(CarryEvent::Kind::kFinished, true));
    previous_last_ = carry_->span.last;
  }
  carry_.reset();
}

CarryEvent OnlineCarryDetector::event(CarryEvent::Kind kind, bool with_frames) const {
  CarryEvent e;
  e.kind = kind;
  e.carry_index = carry_->index;
  e.first_frame = carry_->span.first;
  e.last_frame = carry_->span.last;
  e.decided_at_frame = received_ - 1;
  if (with_frames) add_frames(e);
  return e;
}

void OnlineCarryDetector::add_frames(CarryEvent& e) const {
  e.frames_first = std::max(context_first(e.first_frame), buffer_base_);
  const int64_t count = e.decided_at_frame + 1 - e.frames_first;
  e.frames = Trial::empty({kMarkerNames.begin(), kMarkerNames.end()}, count, rate_);
  e.frames.id = "carry " + std::to_string(e.carry_index);
  for (int64_t f = 0; f < count; ++f) {
    const Frame& frame = buffer_[static_cast<std::size_t>(e.frames_first + f - buffer_base_)];
    std::copy(frame.begin(), frame.end(), e.frames.positions.begin() + f * kMarkerCount * 3);
  }
}

int64_t OnlineCarryDetector::context_first(int64_t first) const {
  return std::max<int64_t>({int64_t{0}, previous_last_ + 1, first - pre_roll_frames_});
}

// Drops the frames no carry can need: those before the pre-roll of the carry
// in progress, of the run in progress, or else of the next frame to be judged.
void OnlineCarryDetector::trim() {
  int64_t keep = next_speed_;
  if (segmenter_.in_run()) keep = std::min(keep, segmenter_.run_first());
  if (carry_) keep = std::min(keep, carry_->span.first);
  keep = context_first(keep);
  while (buffer_base_ < keep && !buffer_.empty()) {
    buffer_.pop_front();
    ++buffer_base_;
  }
  const int64_t bowl_keep = next_speed_ - filter_.lookahead();
  while (bowl_base_ < bowl_keep && !bowl_.empty()) {
    bowl_.pop_front();
    ++bowl_base_;
  }
}

}  // namespace motion
