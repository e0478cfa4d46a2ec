// The one humanoid rig every character animation uses: 23 bones named as
// the VRM 1.0 humanoid (the 21 body bones below), a `root` bone on the floor
// and a `bowl` prop bone.
//
//   root (on the floor under the hips; translates and yaws)
//     hips (translates relative to root)
//       spine - chest - neck - head
//                     - leftShoulder - leftUpperArm - leftLowerArm - leftHand, right the same
//       leftUpperLeg - leftLowerLeg - leftFoot - leftToes, right the same
//     bowl (the carried bowl; translates relative to root)
//
// Rest pose: a T-pose standing on the floor (Y = 0), Y up, metres, facing
// +Z with its left on +X (as glTF wants); every rest rotation is the
// identity. The bone lengths depend on the body height only, through the
// segment proportions of Drillis and Contini as given in Winter,
// "Biomechanics and Motor Control of Human Movement" (4th ed., 2009), Figure
// 4.1 (docs/character-rig.md lists each fraction): two rigs of the same
// height are bit-identical.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <string_view>

namespace motion {

enum class HumanoidBone : int {
  kRoot,
  kHips,
  kSpine,
  kChest,
  kNeck,
  kHead,
  kLeftShoulder,
  kLeftUpperArm,
  kLeftLowerArm,
  kLeftHand,
  kRightShoulder,
  kRightUpperArm,
  kRightLowerArm,
  kRightHand,
  kLeftUpperLeg,
  kLeftLowerLeg,
  kLeftFoot,
  kLeftToes,
  kRightUpperLeg,
  kRightLowerLeg,
  kRightFoot,
  kRightToes,
  kBowl,
};
inline constexpr int kHumanoidBoneCount = 23;

inline constexpr std::size_t bone_index(HumanoidBone b) { return static_cast<std::size_t>(b); }

// The bone's name: "root", "hips", ..., "rightToes", "bowl".
std::string_view humanoid_bone_name(HumanoidBone b);

inline constexpr double kMinBodyHeightM = 1.45;
inline constexpr double kMaxBodyHeightM = 2.05;
inline constexpr double kDefaultBodyHeightM = 1.75;

struct RigBone {
  std::string name;
  int parent = -1;                                        // index into HumanoidRig::bones, -1 for root
  Eigen::Vector3d rest_offset = Eigen::Vector3d::Zero();  // from the parent's head, metres
  // The bone's end beyond its last child, for leaves (head top, finger tips,
  // toe tips, the bowl's rim); zero for bones with children.
  Eigen::Vector3d end_offset = Eigen::Vector3d::Zero();
  bool translates = false;  // root, hips and bowl have a translation track
};

struct HumanoidRig {
  double body_height_m = kDefaultBodyHeightM;
  std::array<RigBone, kHumanoidBoneCount> bones;  // HumanoidBone order, parents first
  // Each bone's length (length()), filled by make_humanoid_rig.
  std::array<double, kHumanoidBoneCount> lengths{};

  const RigBone& bone(HumanoidBone b) const { return bones[bone_index(b)]; }
  // The rest position of a bone's head (world, the T-pose).
  Eigen::Vector3d rest_position(HumanoidBone b) const;
  Eigen::Vector3d rest_position(std::size_t bone) const;
  // A bone's length: the distance to its first child (or to its end).
  double length(HumanoidBone b) const { return lengths[bone_index(b)]; }
};

// The rig for a body of `body_height_m`. Throws std::invalid_argument
// outside [kMinBodyHeightM, kMaxBodyHeightM] or for a non-finite height.
HumanoidRig make_humanoid_rig(double body_height_m);

// Where the hand marker (on the back of the hand) sits along the hand bone,
// as a fraction of the hand's length from the wrist.
inline constexpr double kHandMarkerAlongHand = 0.4;

}  // namespace motion
