// The motion window of a trial: the frames in which the bowl is being carried
// (report chapter 5.2: "frames before and after the motion are removed, by
// determining when the bowl is in motion"; chapter 6 uses the same window).
//
// In the study the bowl rests on one table at the start, is carried, and rests
// on the other table at the end. The window is found from the bowl marker's
// speed:
//  1. The bowl trajectory is taken with every gap filled (linear between the
//     bracketing samples, nearest sample held before the first / after the
//     last one), so occlusions neither start nor stop a motion.
//  2. Positions are smoothed by a centred moving average over
//     position_smoothing_s, then differentiated by central differences over
//     derivative_span_s (p(t+h) - p(t-h)) / 2h; the speed is the norm, in m/s.
//     With ~1 mm marker noise the still bowl's speed stays below ~0.01 m/s.
//  3. Hysteresis (double threshold): a motion segment is a maximal run of
//     frames with speed >= stop_speed_mps that contains at least one frame with
//     speed >= start_speed_mps. So a motion is only recognised once the bowl
//     clearly moves, but its boundaries extend to where the bowl was nearly
//     still (the same rule forwards and backwards in time).
//  4. Segments separated by at most merge_gap_s are merged (a brief pause in a
//     hand-off is one carry); segments shorter than min_duration_s are dropped
//     (a bump of the table, a marker glitch); the longest remaining one is the
//     window (the first one on a tie).
// Every parameter is in seconds or m/s and converted to frames with the
// trial's rate (rounded, at least one frame), so 100 Hz, 119.88 Hz and 240 Hz
// captures of the same motion give the same window up to about a frame.
//
// Frame f is at time f / rate. The window is [first_frame, last_frame],
// inclusive; its duration is (last_frame - first_frame) / rate.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/mocap/trial.h"

namespace motion {

struct MotionWindowOptions {
  std::string marker = "BOWL";         // the marker whose speed defines the motion
  double position_smoothing_s = 0.10;  // moving-average width
  double derivative_span_s = 0.10;     // central difference over +/- half of it
  double start_speed_mps = 0.15;       // a motion must reach this speed
  double stop_speed_mps = 0.05;        // and extends while above this one
  double min_duration_s = 0.30;        // shorter segments are ignored
  double merge_gap_s = 0.50;           // pauses up to this long do not split a motion
};

struct MotionWindow {
  int64_t first_frame = 0;  // inclusive
  int64_t last_frame = 0;   // inclusive
  double frame_rate_hz = 0;
  double peak_speed_mps = 0;  // highest smoothed speed inside the window

  int64_t frames() const { return last_frame - first_frame + 1; }
  double start_s() const { return static_cast<double>(first_frame) / frame_rate_hz; }
  double end_s() const { return static_cast<double>(last_frame) / frame_rate_hz; }
  double duration_s() const { return end_s() - start_s(); }
  double centre_s() const { return 0.5 * (start_s() + end_s()); }
};

// Thrown by motion_window when no window can be found.
class NoMotionError : public std::runtime_error {
 public:
  NoMotionError(std::string trial_id, const std::string& reason)
      : std::runtime_error("trial '" + trial_id + "': no motion window: " + reason), trial_id_(std::move(trial_id)) {}
  const std::string& trial_id() const { return trial_id_; }

 private:
  std::string trial_id_;
};

// Smoothed speed (m/s) of a marker at every frame (steps 1-2 above); all NaN
// when the marker has no present sample.
std::vector<double> smoothed_speed(const Trial& trial, int64_t marker, const MotionWindowOptions& options = {});

// The window, or nullopt when the bowl never moves (then *why_not, when given,
// says why: marker missing, speed never reaches the start threshold, motion
// too short).
std::optional<MotionWindow> find_motion_window(const Trial& trial, const MotionWindowOptions& options = {},
                                               std::string* why_not = nullptr);

// The window, or NoMotionError naming the trial and the reason.
MotionWindow motion_window(const Trial& trial, const MotionWindowOptions& options = {});

}  // namespace motion
