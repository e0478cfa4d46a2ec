#include "core/animation/two_bone_ik.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace motion {
namespace {

using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

// A unit vector orthogonal to `u` (unit), as close to `wanted` as possible.
Vector3d orthogonal_towards(const Vector3d& u, const Vector3d& wanted, const Vector3d& fallback) {
  for (const Vector3d& v : {wanted, fallback, Vector3d(Vector3d::UnitY()), Vector3d(Vector3d::UnitZ())}) {
    const Vector3d p = v - v.dot(u) * u;
    const double n2 = p.squaredNorm();
    if (n2 > 1e-12) return p / std::sqrt(n2);
  }
  return u.unitOrthogonal();
}

// Columns: the bone direction, the in-plane normal towards the bend, the hinge axis (all unit, orthogonal).
Matrix3d hinge_frame(const Vector3d& direction, const Vector3d& axis) {
  Matrix3d f;
  f.col(0) = direction;
  f.col(1) = axis.cross(direction);
  f.col(2) = axis;
  return f;
}

}  // namespace

TwoBoneSolver::TwoBoneSolver(const TwoBoneChain& c) : chain_(c) {
  if (!(c.upper_length > 0) || !(c.lower_length > 0)) throw std::invalid_argument("two-bone IK: lengths must be > 0");
  if (!(c.max_flexion_rad > 0) || !(c.max_flexion_rad < std::numbers::pi)) {
    throw std::invalid_argument("two-bone IK: max_flexion_rad must be in (0, pi)");
  }
  const double l1 = c.upper_length, l2 = c.lower_length;
  nearest_reach_ = std::sqrt(l1 * l1 + l2 * l2 + 2 * l1 * l2 * std::cos(c.max_flexion_rad));
  rest_direction_ = c.rest_direction.normalized();
  rest_pole_ = c.rest_pole.normalized();
  const Vector3d rest_axis = rest_direction_.cross(rest_pole_).normalized();
  rest_frame_transposed_ = hinge_frame(rest_direction_, rest_axis).transpose();
}

TwoBonePose TwoBoneSolver::solve(const Vector3d& start, const Vector3d& target, const Vector3d& pole,
                                 const Vector3d& previous_bend) const {
  const Vector3d to_target = target - start;
  const double distance = to_target.norm();
  const Vector3d u = distance > 1e-9 ? Vector3d(to_target / distance) : rest_direction_;
  const Vector3d side = pole - pole.dot(u) * u;
  const Vector3d previous_side = previous_bend - previous_bend.dot(u) * u;
  return solve(start, target, side + kPreviousBendBlendM * previous_side);
}

TwoBonePose TwoBoneSolver::solve(const Vector3d& start, const Vector3d& target, const Vector3d& pole) const {
  const double l1 = chain_.upper_length, l2 = chain_.lower_length;
  const Vector3d to_target = target - start;
  const double distance = to_target.norm();
  const Vector3d u = distance > 1e-9 ? Vector3d(to_target / distance) : rest_direction_;
  const Vector3d bend = orthogonal_towards(u, pole, rest_pole_);
  const double reach = std::clamp(distance, nearest_reach_, l1 + l2);
  const double cos_start = std::clamp((l1 * l1 + reach * reach - l2 * l2) / (2 * l1 * reach), -1.0, 1.0);
  const double sin_start = std::sqrt(1 - cos_start * cos_start);
  TwoBonePose pose;
  pose.bend = bend;
  const Vector3d upper_direction = cos_start * u + sin_start * bend;
  pose.middle = start + l1 * upper_direction;
  pose.end = start + reach * u;
  const double cos_interior = std::clamp((l1 * l1 + l2 * l2 - reach * reach) / (2 * l1 * l2), -1.0, 1.0);
  pose.flexion_rad = std::numbers::pi - std::acos(cos_interior);
  const Vector3d axis = u.cross(bend);
  pose.upper = Quaterniond(Matrix3d(hinge_frame(upper_direction, axis) * rest_frame_transposed_)).normalized();
  // The lower bone is the upper turned back about the hinge axis by the flexion: a half-angle quaternion
  // from cos(flexion) = -cos_interior.
  const double half_cos = std::sqrt(std::max(0.0, (1 - cos_interior) / 2));
  const double half_sin = std::sqrt(std::max(0.0, (1 + cos_interior) / 2));
  const Quaterniond flex(half_cos, -half_sin * axis.x(), -half_sin * axis.y(), -half_sin * axis.z());
  pose.lower = (flex * pose.upper).normalized();
  return pose;
}

TwoBonePose solve_two_bone(const TwoBoneChain& c, const Vector3d& start, const Vector3d& target, const Vector3d& pole) {
  return TwoBoneSolver(c).solve(start, target, pole);
}

}  // namespace motion
