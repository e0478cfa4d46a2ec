#include "core/animation/two_bone_ik.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace motion {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// A unit vector orthogonal to `u` (unit), as close to `wanted` as possible.
Vector3d orthogonal_towards(const Vector3d& u, const Vector3d& wanted, const Vector3d& fallback) {
  for (const Vector3d& v : {wanted, fallback, Vector3d(Vector3d::UnitY()), Vector3d(Vector3d::UnitZ())}) {
    const Vector3d p = v - v.dot(u) * u;
    if (p.norm() > 1e-6) return p.normalized();
  }
  return u.unitOrthogonal();
}

// Columns: the bone direction, the in-plane normal towards the bend, the hinge axis.
Matrix3d hinge_frame(const Vector3d& direction, const Vector3d& axis) {
  Matrix3d f;
  f.col(0) = direction;
  f.col(1) = axis.cross(direction).normalized();
  f.col(2) = axis;
  return f;
}

}  // namespace

TwoBonePose solve_two_bone(const TwoBoneChain& c, const Vector3d& start, const Vector3d& target, const Vector3d& pole) {
  if (!(c.upper_length > 0) || !(c.lower_length > 0)) throw std::invalid_argument("two-bone IK: lengths must be > 0");
  if (!(c.max_flexion_rad > 0) || !(c.max_flexion_rad < std::numbers::pi)) {
    throw std::invalid_argument("two-bone IK: max_flexion_rad must be in (0, pi)");
  }
  const double l1 = c.upper_length, l2 = c.lower_length;
  const Vector3d to_target = target - start;
  const double distance = to_target.norm();
  const Vector3d u = distance > 1e-9 ? Vector3d(to_target / distance) : c.rest_direction.normalized();
  const Vector3d bend = orthogonal_towards(u, pole, c.rest_pole);
  // The nearest reach: the hinge at its limit (interior angle pi - limit).
  const double nearest = std::sqrt(l1 * l1 + l2 * l2 + 2 * l1 * l2 * std::cos(c.max_flexion_rad));
  const double reach = std::clamp(distance, nearest, l1 + l2);
  const double cos_start = std::clamp((l1 * l1 + reach * reach - l2 * l2) / (2 * l1 * reach), -1.0, 1.0);
  const double sin_start = std::sqrt(1 - cos_start * cos_start);
  TwoBonePose pose;
  pose.middle = start + l1 * (cos_start * u + sin_start * bend);
  pose.end = start + reach * u;
  const double cos_interior = std::clamp((l1 * l1 + l2 * l2 - reach * reach) / (2 * l1 * l2), -1.0, 1.0);
  pose.flexion_rad = std::numbers::pi - std::acos(cos_interior);
  const Vector3d axis = u.cross(bend).normalized();
  const Vector3d rest_axis = c.rest_direction.normalized().cross(c.rest_pole.normalized()).normalized();
  const Matrix3d rest = hinge_frame(c.rest_direction.normalized(), rest_axis);
  const Vector3d upper_direction = (pose.middle - start).normalized();
  const Vector3d lower_direction = (pose.end - pose.middle).normalized();
  pose.upper = Eigen::Quaterniond(Matrix3d(hinge_frame(upper_direction, axis) * rest.transpose())).normalized();
  pose.lower = Eigen::Quaterniond(Matrix3d(hinge_frame(lower_direction, axis) * rest.transpose())).normalized();
  return pose;
}

}  // namespace motion
