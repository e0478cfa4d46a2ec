#include "core/generate/bowl_end_warp.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include "core/mocap/markers.h"

namespace motion {
namespace {

constexpr int kLhnd = 11, kRhnd = 12, kBowl = 15;
constexpr double kStillPathM = 1e-3;

// s(t): the bowl's horizontal path length up to each frame over the whole.
std::vector<double> carry_progress(const FeatureMatrix& motion) {
  const int64_t frames = motion.rows();
  std::vector<double> s(static_cast<std::size_t>(frames), 0.0);
  for (int64_t t = 1; t < frames; ++t) {
    const double dx = motion(t, 3 * kBowl) - motion(t - 1, 3 * kBowl);
    const double dy = motion(t, 3 * kBowl + 1) - motion(t - 1, 3 * kBowl + 1);
    s[static_cast<std::size_t>(t)] = s[static_cast<std::size_t>(t - 1)] + std::hypot(dx, dy);
  }
  const double total = s.back();
  for (int64_t t = 0; t < frames; ++t) {
    double& v = s[static_cast<std::size_t>(t)];
    v = total > kStillPathM ? v / total : static_cast<double>(t) / static_cast<double>(frames - 1);
  }
  return s;
}

}  // namespace

double warp_bowl_end(FeatureMatrix& motion, const SceneValues& requested) {
  if (motion.rows() < 2 || motion.cols() != kFeatureCount) {
    throw std::invalid_argument("warp_bowl_end: a motion of at least 2 frames x 48 values is needed");
  }
  const SceneValues measured = measure_scene(motion, 0.0);
  const double ex = requested[0] - measured[0], ey = requested[1] - measured[1];
  const double h = pelvis_heading(motion, 0);
  const double c = std::cos(h), s = std::sin(h);
  const double lab_x = c * ex - s * ey, lab_y = s * ex + c * ey;
  const std::vector<double> progress = carry_progress(motion);
  for (int64_t t = 0; t < motion.rows(); ++t) {
    const double w = progress[static_cast<std::size_t>(t)];
    for (int m : {kLhnd, kRhnd, kBowl}) {
      motion(t, 3 * m) = static_cast<float>(motion(t, 3 * m) + w * lab_x);
      motion(t, 3 * m + 1) = static_cast<float>(motion(t, 3 * m + 1) + w * lab_y);
    }
  }
  return std::hypot(ex, ey);
}

}  // namespace motion
