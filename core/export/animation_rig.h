// A fitted skeleton (core/mocap/skeleton.h) as the joint hierarchy that
// animation software animates: a rest pose of constant bone offsets and, per
// frame, the root's position and every joint's rotation relative to its
// parent. The BVH and glTF writers write this rig; forward kinematics of it
// gives back the solver's joint positions.
//
// Axes: Y up, metres. The rig's coordinates are the trial's (z up) turned
// about x: (X, Y, Z) = (x, z, -y). In the rest pose the figure stands in a
// T-pose facing +Z with its left on +X: spine and neck straight up, arms
// out along +-X, legs straight down, feet forward and down.
//
// Hierarchy (rig joints are named after the solver's joints, joint_name()):
//   pelvis (root)
//     lumbar - thorax - neck - head - head_top (end)
//                     - left_shoulder - left_elbow - left_hand (end), right the same
//     left_hip - left_knee - left_ankle - left_toe (end), right the same
//
// Rotations: the pelvis, thorax and head take their segment frames (their
// children sit at constant offsets in them). A joint with one bone (lumbar,
// neck, shoulders, elbows, hips, knees, ankles) turns its bone from the rest
// direction onto the solver's by the smallest rotation from a reference: the
// thorax frame for the lumbar joint, the head frame for the neck, the
// parent's orientation for the others. End joints (hands, toes, head top)
// do not rotate. Frames the solver could not fit (a marker missing) take
// the pose of the nearest fitted frame.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/mocap/skeleton.h"

namespace motion {

struct RigJoint {
  std::string name;
  int parent = -1;  // index into AnimationRig::joints, -1 for the root
  // From the parent joint in the rest pose (metres, Y up); zero for the root.
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  bool end = false;            // a leaf without rotation (BVH End Site)
  std::optional<Joint> joint;  // the solver joint it sits on (none for the head top)
};

struct AnimationRig {
  std::vector<RigJoint> joints;  // parents before their children
  double frame_rate_hz = 0;
  int64_t frames = 0;
  std::vector<Eigen::Vector3d> root_positions;             // [frame], Y up
  std::vector<std::vector<Eigen::Quaterniond>> rotations;  // [frame][joint], relative to the parent

  int index_of(const std::string& name) const;  // -1 when there is no such joint
};

// The rig of `skeleton`, animated at `frame_rate_hz`. Throws
// std::invalid_argument for a skeleton without a fitted frame or a rate <= 0.
AnimationRig make_animation_rig(const Skeleton& skeleton, double frame_rate_hz);

// Global positions (Y up) of every rig joint in frame `frame`.
std::vector<Eigen::Vector3d> rig_joint_positions(const AnimationRig& rig, int64_t frame);

// The trial's coordinates (z up) in the rig's (Y up), and back.
Eigen::Vector3d rig_from_trial(const Eigen::Vector3d& trial_point);
Eigen::Vector3d trial_from_rig(const Eigen::Vector3d& rig_point);

}  // namespace motion
