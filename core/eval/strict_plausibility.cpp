#include "core/eval/strict_plausibility.h"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/eval/motion_plausibility.h"
#include "core/eval/torso_box.h"

namespace motion {
namespace {

struct Markers {
  int64_t bowl, lsho, rsho, lasi, rasi, lpsi, rpsi, lhnd, rhnd, ltoe, rtoe;
};

Markers markers_of(const Trial& t) {
  return {t.required_marker_index("BOWL"), t.required_marker_index("LSHO"), t.required_marker_index("RSHO"),
          t.required_marker_index("LASI"), t.required_marker_index("RASI"), t.required_marker_index("LPSI"),
          t.required_marker_index("RPSI"), t.required_marker_index("LHND"), t.required_marker_index("RHND"),
          t.required_marker_index("LTOE"), t.required_marker_index("RTOE")};
}

// All markers of one instant: frame f, or f + s/kSubsteps of the way to f + 1.
class Pose {
 public:
  Pose(const Trial& t, int64_t f, int s) : t_(t), f_(f), w_(static_cast<double>(s) / kSubsteps) {}
  Eigen::Vector3d operator()(int64_t m) const {
    const Eigen::Vector3d a(t_.at(f_, m, 0), t_.at(f_, m, 1), t_.at(f_, m, 2));
    if (w_ == 0) return a;
    const Eigen::Vector3d b(t_.at(f_ + 1, m, 0), t_.at(f_ + 1, m, 1), t_.at(f_ + 1, m, 2));
    return (1 - w_) * a + w_ * b;
  }

 private:
  const Trial& t_;
  int64_t f_;
  double w_;
};

TorsoBox torso_box(const Pose& p, const Markers& m) {
  return torso_box(TorsoMarkers{p(m.lsho), p(m.rsho), p(m.lasi), p(m.rasi), p(m.lpsi), p(m.rpsi)});
}

double mean_shoulder_width(const Trial& t, const Markers& m) {
  double sum = 0;
  for (int64_t f = 0; f < t.frames; ++f) {
    const Pose p(t, f, 0);
    sum += (p(m.rsho) - p(m.lsho)).norm();
  }
  return t.frames > 0 ? sum / static_cast<double>(t.frames) : 0.0;
}

void check_instant(const Pose& p, const Markers& m, double arm_length, MotionFaults& faults) {
  const TorsoBox box = torso_box(p, m);
  if (box.valid) {
    if (box.distance(p(m.bowl)) < kBowlBallRadius) faults.bowl_through_body = true;
    if (box.contains(p(m.lhnd)) || box.contains(p(m.rhnd))) faults.hand_through_torso = true;
  }
  if (p(m.ltoe).z() < -kFloorTolerance || p(m.rtoe).z() < -kFloorTolerance) faults.foot_through_floor = true;
  if ((p(m.lhnd) - p(m.lsho)).norm() > arm_length || (p(m.rhnd) - p(m.rsho)).norm() > arm_length) {
    faults.overreach = true;
  }
}

// Mean toe height over planted steps (both ends within 2 cm of the toe's lowest point), and their count.
void planted_heights(const Trial& t, const Markers& m, double& sum, int64_t& steps) {
  for (int64_t toe : {m.ltoe, m.rtoe}) {
    double lowest = std::numeric_limits<double>::infinity();
    for (int64_t f = 0; f < t.frames; ++f) lowest = std::min(lowest, t.at(f, toe, 2));
    for (int64_t f = 0; f + 1 < t.frames; ++f) {
      if (t.at(f, toe, 2) > lowest + kPlantedHeight || t.at(f + 1, toe, 2) > lowest + kPlantedHeight) continue;
      sum += 0.5 * (t.at(f, toe, 2) + t.at(f + 1, toe, 2));
      ++steps;
    }
  }
}

}  // namespace

int64_t first_frame_inside_torso(const Trial& t, const char* name) {
  // Only the torso's markers and the one asked about are needed.
  Markers m{};
  m.lsho = t.required_marker_index("LSHO");
  m.rsho = t.required_marker_index("RSHO");
  m.lasi = t.required_marker_index("LASI");
  m.rasi = t.required_marker_index("RASI");
  m.lpsi = t.required_marker_index("LPSI");
  m.rpsi = t.required_marker_index("RPSI");
  const int64_t marker = t.required_marker_index(name);
  for (int64_t f = 0; f < t.frames; ++f) {
    const Pose p(t, f, 0);
    const TorsoBox box = torso_box(p, m);
    if (box.valid && box.contains(p(marker))) return f;
  }
  return -1;
}

MotionFaults strict_faults(const Trial& t) {
  const Markers m = markers_of(t);
  const double arm_length = kReachTolerance * kArmToShoulderWidth * mean_shoulder_width(t, m);
  MotionFaults faults;
  for (int64_t f = 0; f < t.frames; ++f) {
    const int substeps = f + 1 < t.frames ? kSubsteps : 1;
    for (int s = 0; s < substeps; ++s) check_instant(Pose(t, f, s), m, arm_length, faults);
  }
  return faults;
}

StrictPlausibility strict_plausibility(const std::vector<Trial>& motions) {
  StrictPlausibility s;
  s.motions = static_cast<int64_t>(motions.size());
  if (motions.empty()) return s;
  double height_sum = 0;
  int64_t planted = 0;
  for (const Trial& t : motions) {
    const MotionFaults f = strict_faults(t);
    s.bowl_through_body += f.bowl_through_body;
    s.hand_through_torso += f.hand_through_torso;
    s.foot_through_floor += f.foot_through_floor;
    s.overreach += f.overreach;
    s.impossible_rate += f.any();
    planted_heights(t, markers_of(t), height_sum, planted);
  }
  const auto n = static_cast<double>(motions.size());
  s.bowl_through_body /= n;
  s.hand_through_torso /= n;
  s.foot_through_floor /= n;
  s.overreach /= n;
  s.impossible_rate /= n;
  s.planted_toe_height_m = planted > 0 ? height_sum / static_cast<double>(planted) : 0.0;
  return s;
}

}  // namespace motion
