// One frame of a character animation from its body targets
// (body_targets.h): every bone's local rotation, and the translations of
// root, hips and bowl, on the fixed bone lengths of a humanoid rig
// (humanoid_rig.h).
//
//   root    on the floor under the hips, turned about Y to the pelvis's heading
//   hips    at the hip joints' midpoint, oriented as the pelvis; lowered
//           when a foot could not otherwise reach its target
//   spine   halfway (slerp) between the pelvis and thorax orientations;
//   chest   the thorax; neck halfway between thorax and head; head the head
//   shoulders (clavicles) turned towards the skeleton's shoulder joints,
//           at most kClavicleLimitRad from rest
//   arms    two-bone IK (two_bone_ik.h) from the rig's shoulder joint to the
//           wrist that puts the hand marker's point of the hand bone at the
//           hand marker; the elbow bends as the skeleton's does, at most
//           150 degrees (towards the side it bent in the previous frame
//           when the skeleton's elbow is almost on the line); the hand
//           continues the forearm
//   legs    two-bone IK from the hip joint to the ankle kept level behind
//           the toe target; the knee bends as the skeleton's does, at most
//           135 degrees (AAOS normal ranges; the side kept as the elbow's);
//           the foot turns towards the toe
//           target; the toes continue the foot
//   bowl    the bowl marker, moved with the rig's hand(s) holding it: each
//           hand within kHoldingHandM of the bowl pulls it by the rig hand's
//           offset from its marker (full weight within 0.25 m, none beyond
//           0.35 m); the bowl turns with the root.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "core/animation/body_targets.h"
#include "core/animation/humanoid_rig.h"
#include "core/animation/two_bone_ik.h"

namespace motion {

inline constexpr double kClavicleLimitRad = 0.35;  // about 20 degrees
inline constexpr double kHoldingHandM = 0.35;

struct CharacterPose {
  // Local to the parent bone (rotations are unit quaternions); bones that do not translate keep their rest
  // offset.
  std::array<Eigen::Vector3d, kHumanoidBoneCount> translation;
  std::array<Eigen::Quaterniond, kHumanoidBoneCount> rotation;
};

// The side each limb's elbow or knee bends to (two_bone_ik.h), carried from one frame to the next; zero
// before the first frame.
struct LimbBends {
  std::array<Eigen::Vector3d, 2> arms{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::array<Eigen::Vector3d, 2> legs{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
};

// The solver of one rig: the rig's limbs are set up once, then solved frame by frame.
class CharacterPoseSolver {
 public:
  explicit CharacterPoseSolver(const HumanoidRig& rig);
  // `targets.toe` are where the toes bones' heads go (already on the rig's
  // floor and locked when planted); `has_bowl` false leaves the bowl at rest.
  CharacterPose solve(const BodyTargets& targets, bool has_bowl) const;
  // One frame of a sequence: `bends` holds the previous frame's limb bends and is given this frame's, so a
  // nearly straight limb keeps its side (TwoBoneSolver::solve with a previous bend).
  CharacterPose solve(const BodyTargets& targets, bool has_bowl, LimbBends& bends) const;

 private:
  HumanoidRig rig_;
  std::array<TwoBoneSolver, 2> arms_, legs_;  // [left, right]
};

// CharacterPoseSolver(rig).solve(targets, has_bowl): `targets.toe` are where the toes bones' heads go (already on the
// rig's floor and locked when planted); `has_bowl` false leaves the bowl at rest.
CharacterPose solve_character_pose(const HumanoidRig& rig, const BodyTargets& targets, bool has_bowl);

}  // namespace motion
