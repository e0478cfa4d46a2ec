// Motion window from the bowl marker's speed; the method (gap handling,
// smoothing, hysteresis thresholds, merging) is described in motion_window.h
// (report chapter 5.2).
#include "core/mocap/preprocessing/motion_window.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/mocap/preprocessing/gap_filling.h"
#include "core/mocap/preprocessing/motion_segments.h"

namespace motion {
namespace {

std::string format_speed(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v;
  return s.str();
}

}  // namespace

std::vector<double> smoothed_speed(const Trial& trial, int64_t marker, const MotionWindowOptions& options) {
  if (marker < 0 || marker >= trial.markers()) throw std::out_of_range("smoothed_speed: marker index out of range");
  if (!(trial.frame_rate_hz > 0))
    throw std::invalid_argument("smoothed_speed: trial '" + trial.id + "' has no frame rate");
  const int64_t n = trial.frames;
  std::vector<double> speed(static_cast<std::size_t>(n), std::numeric_limits<double>::quiet_NaN());
  if (n == 0) return speed;

  // 1. The marker alone, every gap filled.
  Trial one = Trial::empty({trial.marker_names[static_cast<std::size_t>(marker)]}, n, trial.frame_rate_hz);
  for (int64_t f = 0; f < n; ++f)
    for (int a = 0; a < 3; ++a) one.at(f, 0, a) = trial.at(f, marker, a);
  GapFillOptions fill;
  fill.max_gap_s = std::numeric_limits<double>::infinity();
  fill.method = GapMethod::kLinear;
  fill.fill_edges = true;
  fill_gaps(one, fill);
  if (!one.present(0, 0)) return speed;  // no present sample at all

  // 2. The shared speed filter (motion_segments.h).
  const SpeedFilter filter = speed_filter(options, trial.frame_rate_hz);
  const auto position = [&one](int64_t f) {
    return std::array<double, 3>{one.at(f, 0, 0), one.at(f, 0, 1), one.at(f, 0, 2)};
  };
  for (int64_t f = 0; f < n; ++f) speed[static_cast<std::size_t>(f)] = filtered_speed(position, f, n, filter);
  return speed;
}

namespace {

// Step 3: the confirmed hysteresis segments of a speed track.
std::vector<MotionSegment> hysteresis_segments(const std::vector<double>& speed, const MotionWindowOptions& options,
                                               double* peak) {
  HysteresisSegmenter segmenter(options);
  std::vector<MotionSegment> segments;
  for (double v : speed)
    if (auto s = segmenter.feed(v)) segments.push_back(*s);
  if (auto s = segmenter.flush()) segments.push_back(*s);
  *peak = segmenter.peak_speed();
  return segments;
}

// Step 4: segments merged across short pauses.
std::vector<MotionSegment> merge_segments(const std::vector<MotionSegment>& segments, double rate,
                                          const MotionWindowOptions& options) {
  std::vector<MotionSegment> merged = {segments[0]};
  for (std::size_t i = 1; i < segments.size(); ++i) {
    if (within_merge_gap(merged.back().last, segments[i].first, rate, options))
      merged.back().last = segments[i].last;
    else
      merged.push_back(segments[i]);
  }
  return merged;
}

}  // namespace

std::optional<MotionWindow> find_motion_window(const Trial& trial, const MotionWindowOptions& options,
                                               std::string* why_not) {
  auto fail = [&](const std::string& reason) -> std::optional<MotionWindow> {
    if (why_not) *why_not = reason;
    return std::nullopt;
  };
  check_speed_thresholds(options);
  const int64_t marker = trial.marker_index(options.marker);
  if (marker < 0) return fail("the trial has no " + options.marker + " marker");
  const std::vector<double> speed = smoothed_speed(trial, marker, options);
  const int64_t n = trial.frames;
  if (n == 0 || !std::isfinite(speed[0])) return fail("marker " + options.marker + " is missing entirely");

  double peak = 0;
  const std::vector<MotionSegment> segments = hysteresis_segments(speed, options, &peak);
  if (segments.empty())
    return fail("the " + options.marker + " marker never moves faster than " + format_speed(options.start_speed_mps) +
                " m/s (peak " + format_speed(peak) + " m/s)");

  // Drop short segments, keep the longest (the first on a tie).
  const double rate = trial.frame_rate_hz;
  const std::vector<MotionSegment> merged = merge_segments(segments, rate, options);
  const MotionSegment* best = nullptr;
  for (const MotionSegment& s : merged) {
    if (!long_enough(s, rate, options)) continue;
    if (!best || s.last - s.first > best->last - best->first) best = &s;
  }
  if (!best) {
    double longest = 0;
    for (const MotionSegment& s : merged) longest = std::max(longest, static_cast<double>(s.last - s.first) / rate);
    return fail("the " + options.marker + " marker moves for at most " + format_speed(longest) + " s (minimum " +
                format_speed(options.min_duration_s) + " s)");
  }
  MotionWindow w;
  w.first_frame = best->first;
  w.last_frame = best->last;
  w.frame_rate_hz = rate;
  for (int64_t f = w.first_frame; f <= w.last_frame; ++f)
    w.peak_speed_mps = std::max(w.peak_speed_mps, speed[static_cast<std::size_t>(f)]);
  return w;
}

MotionWindow motion_window(const Trial& trial, const MotionWindowOptions& options) {
  std::string why;
  std::optional<MotionWindow> w = find_motion_window(trial, options, &why);
  if (!w) throw NoMotionError(trial.id, why);
  return *w;
}

}  // namespace motion
