#include "core/animation/zxy_euler.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace motion {

Eigen::Vector3d zxy_euler_degrees(const Eigen::Quaterniond& q) {
  constexpr double kDegrees = 180.0 / std::numbers::pi;
  const Eigen::Matrix3d r = q.normalized().toRotationMatrix();
  const double x = std::asin(std::clamp(r(2, 1), -1.0, 1.0));
  double z, y;
  if (std::fabs(r(2, 1)) < 1 - 1e-12) {
    z = std::atan2(-r(0, 1), r(1, 1));
    y = std::atan2(-r(2, 0), r(2, 2));
  } else {  // gimbal lock: x = +-90 degrees, only z +- y is defined; y = 0
    z = std::atan2(r(1, 0), r(0, 0));
    y = 0;
  }
  return {z * kDegrees, x * kDegrees, y * kDegrees};
}

double continued_angle_degrees(double angle, double previous) {
  return angle + 360.0 * std::round((previous - angle) / 360.0);
}

}  // namespace motion
