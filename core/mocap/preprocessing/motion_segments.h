// The rules that turn the bowl's path into motion segments, shared by the
// offline motion window (motion_window.h, a whole trial) and the online carry
// detector (online_carry_detector.h, frames as they arrive):
//  - the speed filter: a centred moving average of the positions over
//    +-smoothing_half frames, then a central difference over +-derivative_half
//    frames, both shrinking at the ends of the known frames;
//  - hysteresis: a segment is a maximal run of frames with speed >=
//    stop_speed_mps that holds at least one frame with speed >= start_speed_mps;
//  - merging: a segment starting at most merge_gap_s after the previous one's
//    last frame continues it;
//  - minimum duration: a merged segment shorter than min_duration_s is no motion.
// Seconds become frames with the trial's rate (rounded; at least one frame
// for the derivative).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <optional>

#include "core/mocap/preprocessing/motion_window.h"

namespace motion {

struct MotionSegment {
  int64_t first = 0;  // inclusive
  int64_t last = 0;   // inclusive
};

struct SpeedFilter {
  int64_t smoothing_half = 0;   // the moving average spans 2 * smoothing_half + 1 frames
  int64_t derivative_half = 1;  // p(f + h) - p(f - h), h = derivative_half
  double rate_hz = 0;

  // Frames after f needed to compute the speed at f away from the end.
  int64_t lookahead() const { return smoothing_half + derivative_half; }
};

SpeedFilter speed_filter(const MotionWindowOptions& options, double rate_hz);

// The smoothed speed (m/s) at frame f of a path of `frames` frames, where
// position(g) gives the (gap-free) xyz of frame g for every g the filter
// reaches: g in [max(0, f - lookahead), min(frames - 1, f + lookahead)].
template <class Position>
double filtered_speed(const Position& position, int64_t f, int64_t frames, const SpeedFilter& filter) {
  auto smoothed = [&](int64_t g) {
    const int64_t lo = g - filter.smoothing_half < 0 ? 0 : g - filter.smoothing_half;
    const int64_t hi = g + filter.smoothing_half > frames - 1 ? frames - 1 : g + filter.smoothing_half;
    std::array<double, 3> sum{0, 0, 0};
    for (int64_t k = lo; k <= hi; ++k) {
      const std::array<double, 3> p = position(k);
      for (int a = 0; a < 3; ++a) sum[static_cast<std::size_t>(a)] += p[static_cast<std::size_t>(a)];
    }
    for (double& v : sum) v /= static_cast<double>(hi - lo + 1);
    return sum;
  };
  const int64_t lo = f - filter.derivative_half < 0 ? 0 : f - filter.derivative_half;
  const int64_t hi = f + filter.derivative_half > frames - 1 ? frames - 1 : f + filter.derivative_half;
  if (hi == lo) return 0;
  const std::array<double, 3> a = smoothed(lo);
  const std::array<double, 3> b = smoothed(hi);
  double sq = 0;
  for (std::size_t i = 0; i < 3; ++i) sq += (b[i] - a[i]) * (b[i] - a[i]);
  return std::sqrt(sq) * filter.rate_hz / static_cast<double>(hi - lo);
}

// Hysteresis over speeds fed in frame order (0, 1, 2, ...).
class HysteresisSegmenter {
 public:
  explicit HysteresisSegmenter(const MotionWindowOptions& options);

  // The speed of the next frame; returns the confirmed segment this frame ends, if any.
  std::optional<MotionSegment> feed(double speed);
  // No more frames: the confirmed segment still running, if any.
  std::optional<MotionSegment> flush();

  int64_t next_frame() const { return next_; }
  bool in_run() const { return in_run_; }
  int64_t run_first() const { return run_first_; }
  bool run_confirmed() const { return confirmed_; }
  double peak_speed() const { return peak_; }  // the highest speed seen in any run

 private:
  double start_, stop_;
  int64_t next_ = 0;
  bool in_run_ = false;
  int64_t run_first_ = 0;
  bool confirmed_ = false;
  double peak_ = 0;
};

// Whether a segment starting at `next_first` continues one ending at `last`.
bool within_merge_gap(int64_t last, int64_t next_first, double rate_hz, const MotionWindowOptions& options);
// Whether a merged segment is long enough to be a motion.
bool long_enough(const MotionSegment& segment, double rate_hz, const MotionWindowOptions& options);
// Throws std::invalid_argument unless start_speed_mps >= stop_speed_mps > 0.
void check_speed_thresholds(const MotionWindowOptions& options);

}  // namespace motion
