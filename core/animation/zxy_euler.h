// Euler angles as BVH files store them: q = Rz(z) * Rx(x) * Ry(y)
// (intrinsic Z, then X, then Y), in degrees, x in [-90, 90].
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace motion {

Eigen::Vector3d zxy_euler_degrees(const Eigen::Quaterniond& q);

// `angle` plus the multiple of 360 degrees nearest to `previous`, so a
// channel has no jumps of 360 degrees between frames.
double continued_angle_degrees(double angle, double previous);

}  // namespace motion
