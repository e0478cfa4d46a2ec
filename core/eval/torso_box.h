// The torso as a box, from one instant's torso markers (metres): base at the
// hip centre (mean of the 4 waist markers), top at the shoulder centre,
// half-width half the shoulder width along the shoulder line, half-depth half
// the distance between the front (ASI) and back (PSI) waist-marker pairs. The
// markers sit on the skin, so the box lies inside the body. The strict
// plausibility check (strict_plausibility.h) and the torso clearance loss
// (torso_clearance_loss.h) both use it.
#pragma once

#include <Eigen/Core>

namespace motion {

struct TorsoMarkers {
  Eigen::Vector3d lsho, rsho, lasi, rasi, lpsi, rpsi;
};

// Where a point leaves a box grown by a margin the shortest way: how deep it
// is inside (metres, > 0 inside) and the outward normal of that face.
struct TorsoExit {
  double depth = 0;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
};

struct TorsoBox {
  Eigen::Vector3d hip = Eigen::Vector3d::Zero(), up = Eigen::Vector3d::Zero();
  Eigen::Vector3d lateral = Eigen::Vector3d::Zero(), depth = Eigen::Vector3d::Zero();
  double length = 0, half_width = 0, half_depth = 0;
  bool valid = false;  // false for a degenerate torso (no length or no width)

  // Distance from p to the box, 0 inside.
  double distance(const Eigen::Vector3d& p) const;
  bool contains(const Eigen::Vector3d& p) const;
  // The exit of p from the box grown by `margin` on every side (depth <= 0
  // and a zero normal outside it).
  TorsoExit exit(const Eigen::Vector3d& p, double margin) const;
};

TorsoBox torso_box(const TorsoMarkers& m);

}  // namespace motion
