// Synthetic carry trials with a known motion window; see synthetic_carry.h.
#include "core/mocap/dataset/synthetic_carry.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "core/mocap/naming/markers.h"
#include "core/random/random.h"

namespace motion {
namespace {

// Body markers relative to the pelvis centre (x forward, y left, z up), metres;
// NaN rows are the hands and the bowl, placed from the bowl instead.
constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
constexpr std::array<std::array<double, 3>, kMarkerCount> kPosture = {{
    {0.08, 0.07, 0.70},     // LFHD
    {0.08, -0.07, 0.70},    // RFHD
    {-0.08, 0.07, 0.68},    // LBHD
    {-0.08, -0.07, 0.68},   // RBHD
    {-0.06, 0.0, 0.50},     // C7
    {0.0, 0.18, 0.45},      // LSHO
    {0.0, -0.18, 0.45},     // RSHO
    {0.10, 0.12, 0.0},      // LASI
    {0.10, -0.12, 0.0},     // RASI
    {-0.10, 0.07, 0.02},    // LPSI
    {-0.10, -0.07, 0.02},   // RPSI
    {kNone, kNone, kNone},  // LHND
    {kNone, kNone, kNone},  // RHND
    {0.12, 0.10, -0.95},    // LTOE
    {0.12, -0.10, -0.95},   // RTOE
    {kNone, kNone, kNone},  // BOWL
}};
constexpr double kPelvisHeight = 1.0;
constexpr double kHandOffset = 0.12;  // hands at bowl +/- y

}  // namespace

Eigen::Vector3d synthetic_bowl_position(const SyntheticCarryOptions& o, double t) {
  const double span = o.move_end_s - o.move_start_s;
  const double u = span > 0 ? std::clamp((t - o.move_start_s) / span, 0.0, 1.0) : (t < o.move_start_s ? 0.0 : 1.0);
  const double s = u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
  Eigen::Vector3d p = o.bowl_start + s * (o.bowl_end - o.bowl_start);
  const double lift = std::sin(std::numbers::pi * u);
  p.z() += o.lift_m * lift * lift;
  return p;
}

Trial make_synthetic_carry(const SyntheticCarryOptions& o) {
  if (!(o.rate_hz > 0) || !(o.duration_s > 0))
    throw std::invalid_argument("make_synthetic_carry: need rate and duration > 0");
  const auto frames = static_cast<int64_t>(std::llround(o.duration_s * o.rate_hz));
  Trial t = Trial::empty({kMarkerNames.begin(), kMarkerNames.end()}, frames, o.rate_hz);
  t.id = o.id;
  Rng rng(o.seed);
  for (int64_t f = 0; f < frames; ++f) {
    const Eigen::Vector3d bowl = synthetic_bowl_position(o, static_cast<double>(f) / o.rate_hz);
    const Eigen::Vector3d pelvis(bowl.x() - o.body_behind_m, bowl.y(), kPelvisHeight);
    for (int m = 0; m < kMarkerCount; ++m) {
      Eigen::Vector3d p;
      if (m == 15) {
        p = bowl;
      } else if (m == 11 || m == 12) {
        p = bowl + Eigen::Vector3d(0, m == 11 ? kHandOffset : -kHandOffset, 0);
      } else {
        const auto& d = kPosture[static_cast<std::size_t>(m)];
        p = pelvis + Eigen::Vector3d(d[0], d[1], d[2]);
      }
      for (int a = 0; a < 3; ++a) t.at(f, m, a) = p[a] + (o.noise_m > 0 ? o.noise_m * standard_normal(rng) : 0.0);
    }
  }
  return t;
}

}  // namespace motion
