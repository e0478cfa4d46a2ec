// Where a motion puts the character's body, frame by frame: the fitted
// skeleton's joints and segment frames (core/mocap/skeleton/skeleton.h) and the hand,
// toe and bowl markers, in the rig's axes (Y up, (X, Y, Z) = trial (x, z,
// -y)) and scaled to the rig's size. The scale is the rig's leg length (hip
// joint to ankle) over the skeleton's, about a point on the floor under the
// bowl's first sample (under the hips' when the motion has no bowl), so
// planted feet stay planted, heights and strides shrink or grow with the
// body, and a placed bowl start stays where it was placed.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

#include "core/mocap/skeleton/skeleton.h"
#include "core/mocap/trial.h"

namespace motion {

struct BodyTargets {
  Eigen::Vector3d hip_centre = Eigen::Vector3d::Zero();  // midpoint of the hip joint centres
  // Segment orientations (unit quaternions); identity: upright, facing +Z, left on +X.
  Eigen::Quaterniond pelvis = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond thorax = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond head = Eigen::Quaterniond::Identity();
  // [left, right]: shoulder and elbow joints, knee joints, the hand and toe markers.
  std::array<Eigen::Vector3d, 2> shoulder, elbow, hand, knee, toe;
  Eigen::Vector3d bowl = Eigen::Vector3d::Zero();  // the BOWL marker
};

struct BodyTargetTrack {
  double frame_rate_hz = 0;
  std::vector<BodyTargets> frames;
  double scale = 1;       // rig size over the skeleton's
  bool has_bowl = false;  // the motion has a BOWL sample
};

// The targets of every frame of `trial` (canonical markers) through its
// fitted `skeleton`; a frame the skeleton could not fit, or without a bowl
// sample, takes the nearest frame that has one. Throws
// std::invalid_argument for a skeleton without a fitted frame.
BodyTargetTrack body_targets(const Skeleton& skeleton, const Trial& trial, double rig_leg_length_m);

// The targets at times k / frame_rate_hz, k = 0 ... frames-1: positions on
// natural cubic splines (C2), orientations by slerp.
std::vector<BodyTargets> resample_body_targets(const BodyTargetTrack& track, double frame_rate_hz, int64_t frames);

// Frames at `frame_rate_hz` over the track's span: floor(span * rate) + 1.
int64_t resampled_frame_count(const BodyTargetTrack& track, double frame_rate_hz);

// Trial (z up) to rig (Y up) axes: (x, y, z) -> (x, z, -y).
Eigen::Vector3d rig_axes_from_trial(const Eigen::Vector3d& trial_point);

}  // namespace motion
