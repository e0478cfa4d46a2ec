#include "core/eval/motion_plausibility.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

namespace motion {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Eigen::Vector3d position(const Trial& t, int64_t f, int64_t m) { return {t.at(f, m, 0), t.at(f, m, 1), t.at(f, m, 2)}; }

// Mean over the pairs of the std over time of the pair's distance.
double rigid_std(const Trial& t, const std::vector<const char*>& names) {
  std::vector<int64_t> ms;
  for (const char* n : names) ms.push_back(t.required_marker_index(n));
  double sum = 0;
  int pairs = 0;
  for (std::size_t a = 0; a < ms.size(); ++a) {
    for (std::size_t b = a + 1; b < ms.size(); ++b) {
      double s = 0, s2 = 0;
      for (int64_t f = 0; f < t.frames; ++f) {
        const double d = (position(t, f, ms[a]) - position(t, f, ms[b])).norm();
        s += d;
        s2 += d * d;
      }
      const auto n = static_cast<double>(t.frames);
      sum += std::sqrt(std::max(0.0, s2 / n - (s / n) * (s / n)));
      ++pairs;
    }
  }
  return sum / pairs;
}

}  // namespace

MotionPlausibility motion_plausibility(const std::vector<Trial>& motions) {
  MotionPlausibility s;
  s.motions = static_cast<int64_t>(motions.size());
  if (motions.empty()) return s;
  double bowl_hand = 0, sliding = 0;
  int64_t moving_frames = 0, planted_steps = 0;
  for (const Trial& t : motions) {
    s.head_rigid_std_m += rigid_std(t, {"LFHD", "RFHD", "LBHD", "RBHD"});
    s.shoulder_rigid_std_m += rigid_std(t, {"LSHO", "RSHO"});
    s.waist_rigid_std_m += rigid_std(t, {"LASI", "RASI", "LPSI", "RPSI"});
    const int64_t bowl = t.required_marker_index("BOWL"), lh = t.required_marker_index("LHND"),
                  rh = t.required_marker_index("RHND");
    const double dt = 1.0 / t.frame_rate_hz;
    for (int64_t f = 0; f + 1 < t.frames; ++f) {
      const double speed = (position(t, f + 1, bowl) - position(t, f, bowl)).norm() / dt;
      if (speed <= 0.15) continue;
      const Eigen::Vector3d b = 0.5 * (position(t, f, bowl) + position(t, f + 1, bowl));
      const Eigen::Vector3d l = 0.5 * (position(t, f, lh) + position(t, f + 1, lh));
      const Eigen::Vector3d r = 0.5 * (position(t, f, rh) + position(t, f + 1, rh));
      bowl_hand += std::min((b - l).norm(), (b - r).norm());
      ++moving_frames;
    }
    for (const char* toe : {"LTOE", "RTOE"}) {
      const int64_t m = t.required_marker_index(toe);
      double lowest = std::numeric_limits<double>::infinity();
      for (int64_t f = 0; f < t.frames; ++f) lowest = std::min(lowest, t.at(f, m, 2));
      for (int64_t f = 0; f + 1 < t.frames; ++f) {
        if (t.at(f, m, 2) > lowest + kPlantedHeight || t.at(f + 1, m, 2) > lowest + kPlantedHeight) continue;
        const double dx = t.at(f + 1, m, 0) - t.at(f, m, 0), dy = t.at(f + 1, m, 1) - t.at(f, m, 1);
        sliding += std::hypot(dx, dy) / dt;
        ++planted_steps;
      }
    }
  }
  const auto n = static_cast<double>(motions.size());
  s.head_rigid_std_m /= n;
  s.shoulder_rigid_std_m /= n;
  s.waist_rigid_std_m /= n;
  s.bowl_hand_distance_m = moving_frames > 0 ? bowl_hand / static_cast<double>(moving_frames) : kNaN;
  s.foot_sliding_mps = planted_steps > 0 ? sliding / static_cast<double>(planted_steps) : 0.0;
  return s;
}

}  // namespace motion
