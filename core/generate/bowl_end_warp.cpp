#include "core/generate/bowl_end_warp.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "core/eval/strict_plausibility.h"
#include "core/eval/torso_box.h"
#include "core/mocap/naming/markers.h"

namespace motion {
namespace {

constexpr int kLsho = 5, kRsho = 6, kLhnd = 11, kRhnd = 12, kBowl = 15;
constexpr double kStillPathM = 1e-3;
constexpr int kShareSteps = 40;  // beta in steps of 1/40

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

Eigen::Vector3d point(const FeatureMatrix& m, int64_t t, int k) {
  return {m(t, 3 * k), m(t, 3 * k + 1), m(t, 3 * k + 2)};
}

// How deep the hands and the bowl's ball are in the torso box at frame t,
// with the arms and bowl moved by `arms` and the torso by `body`.
std::array<double, 3> torso_depths(const FeatureMatrix& m, int64_t t, const Eigen::Vector3d& arms,
                                   const Eigen::Vector3d& body) {
  const auto at = [&](int k) { return Eigen::Vector3d(point(m, t, k) + body); };
  const TorsoBox box = torso_box(TorsoMarkers{at(kLsho), at(kRsho), at(7), at(8), at(9), at(10)});
  return {box.exit(point(m, t, kLhnd) + arms, 0.0).depth, box.exit(point(m, t, kRhnd) + arms, 0.0).depth,
          box.exit(point(m, t, kBowl) + arms, kBowlBallRadius).depth};
}

// Whether, with the body taking beta of the shift, every hand stays within
// max(its reach, its generated distance) of its shoulder and no hand or bowl
// goes deeper into the torso than generated.
bool keeps_the_body_whole(const FeatureMatrix& m, const std::vector<double>& s, const Eigen::Vector3d& shift,
                          double beta, const std::optional<std::array<double, 2>>& reach) {
  const int hands[] = {kLhnd, kRhnd}, shoulders[] = {kLsho, kRsho};
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  for (int64_t t = 0; t < m.rows(); ++t) {
    const double w = s[static_cast<std::size_t>(t)];
    if (w == 0) continue;
    for (int k = 0; reach && k < 2; ++k) {
      const Eigen::Vector3d arm = point(m, t, hands[k]) - point(m, t, shoulders[k]);
      const double limit = std::max((*reach)[static_cast<std::size_t>(k)], arm.norm());
      if ((arm + (1 - beta) * w * shift).norm() > limit + 1e-9) return false;
    }
    const std::array<double, 3> before = torso_depths(m, t, zero, zero);
    const std::array<double, 3> after = torso_depths(m, t, w * shift, beta * w * shift);
    for (std::size_t i = 0; i < 3; ++i) {
      if (after[i] > std::max(0.0, before[i]) + 1e-9) return false;
    }
  }
  return true;
}

// The smallest share of kShareSteps steps that keeps the body whole (1 always does).
double body_share(const FeatureMatrix& m, const std::vector<double>& s, const Eigen::Vector3d& shift,
                  const std::optional<std::array<double, 2>>& reach) {
  for (int i = 0; i < kShareSteps; ++i) {
    const double beta = static_cast<double>(i) / kShareSteps;
    if (keeps_the_body_whole(m, s, shift, beta, reach)) return beta;
  }
  return 1.0;
}

}  // namespace

BowlEndWarp warp_bowl_end(FeatureMatrix& motion, const SceneValues& requested,
                          const std::optional<std::array<double, 2>>& reach_m) {
  if (motion.rows() < 2 || motion.cols() != kFeatureCount) {
    throw std::invalid_argument("warp_bowl_end: a motion of at least 2 frames x 48 values is needed");
  }
  const SceneValues measured = measure_scene(motion, 0.0);
  const double ex = requested[0] - measured[0], ey = requested[1] - measured[1];
  const double h = pelvis_heading(motion, 0);
  const double c = std::cos(h), sn = std::sin(h);
  const Eigen::Vector3d shift(c * ex - sn * ey, sn * ex + c * ey, 0.0);
  const std::vector<double> progress = carry_progress(motion);
  const double beta = body_share(motion, progress, shift, reach_m);
  for (int64_t t = 0; t < motion.rows(); ++t) {
    const double w = progress[static_cast<std::size_t>(t)];
    for (int m = 0; m < kMarkerCount; ++m) {
      const double share = (m == kLhnd || m == kRhnd || m == kBowl) ? 1.0 : beta;
      for (int a = 0; a < 2; ++a)
        motion(t, 3 * m + a) = static_cast<float>(motion(t, 3 * m + a) + share * w * shift[a]);
    }
  }
  return {std::hypot(ex, ey), beta};
}

}  // namespace motion
