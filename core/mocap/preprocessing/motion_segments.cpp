// The motion-segment rules shared by the offline window and the online detector.
#include "core/mocap/preprocessing/motion_segments.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace motion {
namespace {

// Rounded; at most 2^40 frames, so the frame arithmetic cannot overflow at any rate.
int64_t frames_for(double seconds, double rate_hz) {
  const double frames = seconds * rate_hz;
  if (!(frames < 0x1p40)) return int64_t{1} << 40;
  return std::max<int64_t>(0, static_cast<int64_t>(std::llround(frames)));
}

}  // namespace

SpeedFilter speed_filter(const MotionWindowOptions& options, double rate_hz) {
  SpeedFilter f;
  f.smoothing_half = frames_for(0.5 * options.position_smoothing_s, rate_hz);
  f.derivative_half = std::max<int64_t>(1, frames_for(0.5 * options.derivative_span_s, rate_hz));
  f.rate_hz = rate_hz;
  return f;
}

HysteresisSegmenter::HysteresisSegmenter(const MotionWindowOptions& options)
    : start_(options.start_speed_mps), stop_(options.stop_speed_mps) {}

std::optional<MotionSegment> HysteresisSegmenter::feed(double speed) {
  const int64_t f = next_++;
  if (speed >= stop_) {
    if (!in_run_) {
      in_run_ = true;
      run_first_ = f;
      confirmed_ = false;
    }
    confirmed_ = confirmed_ || speed >= start_;
    peak_ = std::max(peak_, speed);
    return std::nullopt;
  }
  if (!in_run_) return std::nullopt;
  in_run_ = false;
  if (!confirmed_) return std::nullopt;
  return MotionSegment{run_first_, f - 1};
}

std::optional<MotionSegment> HysteresisSegmenter::flush() {
  if (!in_run_) return std::nullopt;
  in_run_ = false;
  if (!confirmed_) return std::nullopt;
  return MotionSegment{run_first_, next_ - 1};
}

bool within_merge_gap(int64_t last, int64_t next_first, double rate_hz, const MotionWindowOptions& options) {
  return static_cast<double>(next_first - last) / rate_hz <= options.merge_gap_s + 1e-9;
}

bool long_enough(const MotionSegment& segment, double rate_hz, const MotionWindowOptions& options) {
  return static_cast<double>(segment.last - segment.first) / rate_hz + 1e-9 >= options.min_duration_s;
}

void check_speed_thresholds(const MotionWindowOptions& options) {
  if (!(options.start_speed_mps >= options.stop_speed_mps) || !(options.stop_speed_mps > 0))
    throw std::invalid_argument("motion window: need start_speed_mps >= stop_speed_mps > 0");
}

}  // namespace motion
