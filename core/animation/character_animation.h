// A motion on the canonical markers as a character animation on the
// humanoid rig (humanoid_rig.h): the markers' skeleton is fitted
// (core/mocap/skeleton/skeleton.h), its joints and the markers become body targets
// scaled to the rig (body_targets.h), resampled to the requested rate
// (natural cubic splines for positions, slerp for rotations), the planted
// toes are locked (foot_locking.h), and every frame is solved on the rig's
// fixed bone lengths (character_pose_solver.h).
//
// Root motion: kWorld, the root travels and turns as the person did;
// kInPlace, the root stays at the origin facing +Z and the rest of the body
// keeps its motion relative to the root.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

#include "core/animation/body_targets.h"
#include "core/animation/character_pose_solver.h"
#include "core/animation/foot_locking.h"
#include "core/animation/humanoid_rig.h"
#include "core/mocap/trial.h"

namespace motion {

enum class RootMotion { kWorld, kInPlace };

struct CharacterAnimationOptions {
  double frame_rate_hz = 30;  // > 0 and at most kMaxCharacterRateHz
  RootMotion root_motion = RootMotion::kWorld;
  double body_height_m = kDefaultBodyHeightM;
};
inline constexpr double kMaxCharacterRateHz = 1000;

struct CharacterAnimation {
  HumanoidRig rig;
  double frame_rate_hz = 0;
  int64_t frames = 0;  // floor(span * rate) + 1 over the motion's span
  RootMotion root_motion = RootMotion::kWorld;
  std::vector<CharacterPose> poses;  // [frame]
  FootContacts contacts;             // [frame][left, right], of the toe targets
  // The targets each frame was solved for (world: before kInPlace moves the root).
  std::vector<BodyTargets> targets;
  double scale = 1;  // rig size over the skeleton's (body_targets.h)
  bool has_bowl = false;
};

struct BoneTransform {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
};
using BoneTransforms = std::array<BoneTransform, kHumanoidBoneCount>;

// Every bone's world transform in `frame` (forward kinematics).
// Throws std::out_of_range for a frame outside the animation.
BoneTransforms bone_world_transforms(const CharacterAnimation& animation, int64_t frame);

// Where the rig puts a hand marker (side 0 left, 1 right): the point
// kHandMarkerAlongHand along the hand bone, world.
Eigen::Vector3d rig_hand_marker(const HumanoidRig& rig, const BoneTransforms& world, int side);

// Throws std::invalid_argument for a trial without the canonical body
// markers, a frame rate <= 0 or above kMaxCharacterRateHz, a trial rate
// <= 0, or a body height outside the rig's range.
CharacterAnimation animate_character(const Trial& canonical_trial, const CharacterAnimationOptions& options);

}  // namespace motion
