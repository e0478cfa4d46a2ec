#include "core/sim/movement_stats.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace motion::sim {

std::vector<double> marker_speed(const Trial& trial, int64_t marker, double smoothing_s) {
  const int64_t n = trial.frames;
  std::vector<double> pos(static_cast<std::size_t>(3 * n), std::numeric_limits<double>::quiet_NaN());
  std::vector<int64_t> present;
  for (int64_t f = 0; f < n; ++f)
    if (trial.present(f, marker)) present.push_back(f);
  if (present.empty() || n < 2) return {};
  // Gap filling: linear between present samples, held before the first and after the last.
  std::size_t k = 0;
  for (int64_t f = 0; f < n; ++f) {
    while (k + 1 < present.size() && present[k + 1] <= f) ++k;
    const int64_t a = present[k];
    const int64_t b = (f > a && k + 1 < present.size()) ? present[k + 1] : a;
    const double w = b > a ? static_cast<double>(f - a) / static_cast<double>(b - a) : 0.0;
    for (int ax = 0; ax < 3; ++ax)
      pos[static_cast<std::size_t>(3 * f + ax)] =
          (f < a) ? trial.at(a, marker, ax) : (1 - w) * trial.at(a, marker, ax) + w * trial.at(b, marker, ax);
  }
  // Centred moving average.
  const int64_t half = std::max<int64_t>(0, std::llround(smoothing_s * trial.frame_rate_hz) / 2);
  std::vector<double> smooth(pos.size());
  for (int64_t f = 0; f < n; ++f) {
    const int64_t lo = std::max<int64_t>(0, f - half), hi = std::min<int64_t>(n - 1, f + half);
    for (int ax = 0; ax < 3; ++ax) {
      double s = 0;
      for (int64_t g = lo; g <= hi; ++g) s += pos[static_cast<std::size_t>(3 * g + ax)];
      smooth[static_cast<std::size_t>(3 * f + ax)] = s / static_cast<double>(hi - lo + 1);
    }
  }
  std::vector<double> speed(static_cast<std::size_t>(n));
  for (int64_t f = 0; f < n; ++f) {
    const int64_t a = std::max<int64_t>(0, f - 1), b = std::min<int64_t>(n - 1, f + 1);
    double s2 = 0;
    for (int ax = 0; ax < 3; ++ax) {
      const double d = smooth[static_cast<std::size_t>(3 * b + ax)] - smooth[static_cast<std::size_t>(3 * a + ax)];
      s2 += d * d;
    }
    speed[static_cast<std::size_t>(f)] = std::sqrt(s2) * trial.frame_rate_hz / static_cast<double>(b - a);
  }
  return speed;
}

std::vector<Movement> find_movements(const std::vector<double>& speed, double rate_hz, double threshold,
                                     double min_duration_s) {
  std::vector<Movement> out;
  if (speed.empty()) return out;
  const double peak = *std::max_element(speed.begin(), speed.end());
  const double level = threshold * peak;
  const auto n = static_cast<int64_t>(speed.size());
  int64_t f = 0;
  while (f < n) {
    if (speed[static_cast<std::size_t>(f)] < level) {
      ++f;
      continue;
    }
    int64_t e = f;
    while (e + 1 < n && speed[static_cast<std::size_t>(e + 1)] >= level) ++e;
    if (static_cast<double>(e - f + 1) / rate_hz >= min_duration_s && e > f) {
      Movement m;
      m.first_frame = f;
      m.last_frame = e;
      m.duration_s = static_cast<double>(e - f) / rate_hz;
      int64_t at = f;
      double sum = 0;
      for (int64_t g = f; g <= e; ++g) {
        sum += speed[static_cast<std::size_t>(g)];
        if (speed[static_cast<std::size_t>(g)] > speed[static_cast<std::size_t>(at)]) at = g;
      }
      m.peak_speed = speed[static_cast<std::size_t>(at)];
      m.mean_speed = sum / static_cast<double>(e - f + 1);
      m.peak_to_mean = m.peak_speed / m.mean_speed;
      m.time_to_peak = static_cast<double>(at - f) / static_cast<double>(e - f);
      out.push_back(m);
    }
    f = e + 1;
  }
  return out;
}

}  // namespace motion::sim
