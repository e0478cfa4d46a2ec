// Motion window from the bowl marker's speed; the method (gap handling,
// smoothing, hysteresis thresholds, merging) is described in motion_window.h
// (report chapter 5.2).
#include "core/mocap/motion_window.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/mocap/gap_filling.h"

namespace motion {
namespace {

// Rounded; at most 2^40 frames, so the frame arithmetic cannot overflow at any rate.
int64_t frames_for(double seconds, double rate_hz) {
  const double frames = seconds * rate_hz;
  if (!(frames < 0x1p40)) return int64_t{1} << 40;
  return std::max<int64_t>(0, static_cast<int64_t>(std::llround(frames)));
}

std::string format_speed(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v;
  return s.str();
}

struct Segment {
  int64_t first;
  int64_t last;
};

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

  // 2a. Centred moving average (window shrinks at the ends), via prefix sums.
  const int64_t hs = frames_for(0.5 * options.position_smoothing_s, trial.frame_rate_hz);
  std::vector<double> prefix(static_cast<std::size_t>((n + 1) * 3), 0.0);
  for (int64_t f = 0; f < n; ++f)
    for (int a = 0; a < 3; ++a)
      prefix[static_cast<std::size_t>((f + 1) * 3 + a)] = prefix[static_cast<std::size_t>(f * 3 + a)] + one.at(f, 0, a);
  std::vector<double> smooth(static_cast<std::size_t>(n * 3));
  for (int64_t f = 0; f < n; ++f) {
    const int64_t lo = std::max<int64_t>(0, f - hs);
    const int64_t hi = std::min<int64_t>(n - 1, f + hs);
    for (int a = 0; a < 3; ++a)
      smooth[static_cast<std::size_t>(f * 3 + a)] =
          (prefix[static_cast<std::size_t>((hi + 1) * 3 + a)] - prefix[static_cast<std::size_t>(lo * 3 + a)]) /
          static_cast<double>(hi - lo + 1);
  }

  // 2b. Central differences over +/- hd frames (one-sided at the ends).
  const int64_t hd = std::max<int64_t>(1, frames_for(0.5 * options.derivative_span_s, trial.frame_rate_hz));
  for (int64_t f = 0; f < n; ++f) {
    const int64_t lo = std::max<int64_t>(0, f - hd);
    const int64_t hi = std::min<int64_t>(n - 1, f + hd);
    if (hi == lo) {
      speed[static_cast<std::size_t>(f)] = 0;
      continue;
    }
    double sq = 0;
    for (int a = 0; a < 3; ++a) {
      const double d = smooth[static_cast<std::size_t>(hi * 3 + a)] - smooth[static_cast<std::size_t>(lo * 3 + a)];
      sq += d * d;
    }
    speed[static_cast<std::size_t>(f)] = std::sqrt(sq) * trial.frame_rate_hz / static_cast<double>(hi - lo);
  }
  return speed;
}

std::optional<MotionWindow> find_motion_window(const Trial& trial, const MotionWindowOptions& options,
                                               std::string* why_not) {
  auto fail = [&](const std::string& reason) -> std::optional<MotionWindow> {
    if (why_not) *why_not = reason;
    return std::nullopt;
  };
  if (!(options.start_speed_mps >= options.stop_speed_mps) || !(options.stop_speed_mps > 0))
    throw std::invalid_argument("find_motion_window: need start_speed_mps >= stop_speed_mps > 0");
  const int64_t marker = trial.marker_index(options.marker);
  if (marker < 0) return fail("the trial has no " + options.marker + " marker");
  const std::vector<double> speed = smoothed_speed(trial, marker, options);
  const int64_t n = trial.frames;
  if (n == 0 || !std::isfinite(speed[0])) return fail("marker " + options.marker + " is missing entirely");

  // 3. Hysteresis segments.
  std::vector<Segment> segments;
  double peak = 0;
  for (int64_t f = 0; f < n;) {
    if (speed[static_cast<std::size_t>(f)] < options.stop_speed_mps) {
      ++f;
      continue;
    }
    const int64_t first = f;
    bool confirmed = false;
    while (f < n && speed[static_cast<std::size_t>(f)] >= options.stop_speed_mps) {
      confirmed = confirmed || speed[static_cast<std::size_t>(f)] >= options.start_speed_mps;
      peak = std::max(peak, speed[static_cast<std::size_t>(f)]);
      ++f;
    }
    if (confirmed) segments.push_back({first, f - 1});
  }
  if (segments.empty())
    return fail("the " + options.marker + " marker never moves faster than " + format_speed(options.start_speed_mps) +
                " m/s (peak " + format_speed(peak) + " m/s)");

  // 4. Merge close segments, drop short ones, keep the longest.
  const double rate = trial.frame_rate_hz;
  std::vector<Segment> merged = {segments[0]};
  for (std::size_t i = 1; i < segments.size(); ++i) {
    if (static_cast<double>(segments[i].first - merged.back().last) / rate <= options.merge_gap_s + 1e-9)
      merged.back().last = segments[i].last;
    else
      merged.push_back(segments[i]);
  }
  const Segment* best = nullptr;
  for (const Segment& s : merged) {
    if (static_cast<double>(s.last - s.first) / rate + 1e-9 < options.min_duration_s) continue;
    if (!best || s.last - s.first > best->last - best->first) best = &s;
  }
  if (!best) {
    double longest = 0;
    for (const Segment& s : merged) longest = std::max(longest, static_cast<double>(s.last - s.first) / rate);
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
