// Rotations sampled at uniformly spaced knots t_i = i * step, read at any
// time by spherical linear interpolation (slerp) between the two nearest
// knots along the shorter arc. Outside [0, (n-1) * step] it holds the end
// rotation.
#pragma once

#include <Eigen/Geometry>
#include <vector>

namespace motion {

class RotationTrack {
 public:
  // Throws std::invalid_argument for no key or a step <= 0. Keys are normalised.
  RotationTrack(std::vector<Eigen::Quaterniond> keys, double step);

  Eigen::Quaterniond operator()(double t) const;

 private:
  std::vector<Eigen::Quaterniond> keys_;
  double step_;
};

}  // namespace motion
