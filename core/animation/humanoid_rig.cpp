#include "core/animation/humanoid_rig.h"

#include <cmath>
#include <stdexcept>

namespace motion {
namespace {

using Eigen::Vector3d;

constexpr std::array<std::string_view, kHumanoidBoneCount> kBoneNames = {
    "root",          "hips",          "spine",        "chest",        "neck",          "head",
    "leftShoulder",  "leftUpperArm",  "leftLowerArm", "leftHand",     "rightShoulder", "rightUpperArm",
    "rightLowerArm", "rightHand",     "leftUpperLeg", "leftLowerLeg", "leftFoot",      "leftToes",
    "rightUpperLeg", "rightLowerLeg", "rightFoot",    "rightToes",    "bowl",
};

// Heights above the floor and lengths as fractions of the body height H.
// Winter (2009), Figure 4.1 (Drillis and Contini 1966): greater trochanter
// 0.530 (the hip joints), knee 0.285, ankle 0.039, chest 0.720, shoulder
// 0.818, upper arm 0.186, forearm 0.146, hand 0.108, foot length 0.152.
// The spine's split below the chest, the neck and head joints, the
// shoulder joints and the hip joints' spacing are this rig's choices
// (docs/character-rig.md).
struct Proportions {
  static constexpr double kHipJoint = 0.530, kKnee = 0.285, kAnkle = 0.039;
  static constexpr double kSpine = 0.590, kChest = 0.720, kNeck = 0.840, kHead = 0.900, kTop = 1.000;
  static constexpr double kClavicle = 0.790, kShoulderJoint = 0.800;
  static constexpr double kClavicleOut = 0.020, kShoulderJointOut = 0.110, kHipJointOut = 0.052;
  static constexpr double kUpperArm = 0.186, kForearm = 0.146, kHand = 0.108;
  static constexpr double kAnkleToBall = 0.090, kBallHeight = 0.009, kToes = 0.040;
  static constexpr double kBowlHeight = 0.500, kBowlForward = 0.150;
};
constexpr double kBowlRimM = 0.05;  // the bowl bone's end above its head

void set(HumanoidRig& rig, HumanoidBone b, HumanoidBone parent, const Vector3d& offset, bool translates = false) {
  RigBone& bone = rig.bones[bone_index(b)];
  bone.name = std::string(humanoid_bone_name(b));
  bone.parent = static_cast<int>(bone_index(parent));
  bone.rest_offset = offset;
  bone.translates = translates;
}

void set_arm(HumanoidRig& rig, double h, double side, const std::array<HumanoidBone, 4>& arm) {
  using P = Proportions;
  set(rig, arm[0], HumanoidBone::kChest, {side * P::kClavicleOut * h, (P::kClavicle - P::kChest) * h, 0});
  set(rig, arm[1], arm[0],
      {side * (P::kShoulderJointOut - P::kClavicleOut) * h, (P::kShoulderJoint - P::kClavicle) * h, 0});
  set(rig, arm[2], arm[1], {side * P::kUpperArm * h, 0, 0});
  set(rig, arm[3], arm[2], {side * P::kForearm * h, 0, 0});
  rig.bones[bone_index(arm[3])].end_offset = {side * P::kHand * h, 0, 0};
}

void set_leg(HumanoidRig& rig, double h, double side, const std::array<HumanoidBone, 4>& leg) {
  using P = Proportions;
  set(rig, leg[0], HumanoidBone::kHips, {side * P::kHipJointOut * h, 0, 0});
  set(rig, leg[1], leg[0], {0, (P::kKnee - P::kHipJoint) * h, 0});
  set(rig, leg[2], leg[1], {0, (P::kAnkle - P::kKnee) * h, 0});
  set(rig, leg[3], leg[2], {0, (P::kBallHeight - P::kAnkle) * h, P::kAnkleToBall * h});
  rig.bones[bone_index(leg[3])].end_offset = {0, 0, P::kToes * h};
}

}  // namespace

std::string_view humanoid_bone_name(HumanoidBone b) { return kBoneNames[bone_index(b)]; }

Vector3d HumanoidRig::rest_position(std::size_t b) const {
  Vector3d p = Vector3d::Zero();
  for (int i = static_cast<int>(b); i >= 0; i = bones[static_cast<std::size_t>(i)].parent)
    p += bones[static_cast<std::size_t>(i)].rest_offset;
  return p;
}

Vector3d HumanoidRig::rest_position(HumanoidBone b) const { return rest_position(bone_index(b)); }

namespace {

// The distance from each bone's head to its first child's (or to its end).
std::array<double, kHumanoidBoneCount> bone_lengths(const std::array<RigBone, kHumanoidBoneCount>& bones) {
  std::array<double, kHumanoidBoneCount> lengths{};
  for (std::size_t i = 0; i < bones.size(); ++i) {
    lengths[i] = bones[i].end_offset.norm();
    for (std::size_t c = i + 1; c < bones.size(); ++c) {
      if (bones[c].parent == static_cast<int>(i)) {
        lengths[i] = bones[c].rest_offset.norm();
        break;
      }
    }
  }
  return lengths;
}

}  // namespace

HumanoidRig make_humanoid_rig(double h) {
  if (!std::isfinite(h) || h < kMinBodyHeightM || h > kMaxBodyHeightM) {
    throw std::invalid_argument("body_height_m: must be in [1.45, 2.05] m");
  }
  using P = Proportions;
  using B = HumanoidBone;
  HumanoidRig rig;
  rig.body_height_m = h;
  rig.bones[bone_index(B::kRoot)].name = "root";
  rig.bones[bone_index(B::kRoot)].translates = true;
  set(rig, B::kHips, B::kRoot, {0, P::kHipJoint * h, 0}, true);
  set(rig, B::kSpine, B::kHips, {0, (P::kSpine - P::kHipJoint) * h, 0});
  set(rig, B::kChest, B::kSpine, {0, (P::kChest - P::kSpine) * h, 0});
  set(rig, B::kNeck, B::kChest, {0, (P::kNeck - P::kChest) * h, 0});
  set(rig, B::kHead, B::kNeck, {0, (P::kHead - P::kNeck) * h, 0});
  rig.bones[bone_index(B::kHead)].end_offset = {0, (P::kTop - P::kHead) * h, 0};
  set_arm(rig, h, +1, {B::kLeftShoulder, B::kLeftUpperArm, B::kLeftLowerArm, B::kLeftHand});
  set_arm(rig, h, -1, {B::kRightShoulder, B::kRightUpperArm, B::kRightLowerArm, B::kRightHand});
  set_leg(rig, h, +1, {B::kLeftUpperLeg, B::kLeftLowerLeg, B::kLeftFoot, B::kLeftToes});
  set_leg(rig, h, -1, {B::kRightUpperLeg, B::kRightLowerLeg, B::kRightFoot, B::kRightToes});
  set(rig, B::kBowl, B::kRoot, {0, P::kBowlHeight * h, P::kBowlForward * h}, true);
  rig.bones[bone_index(B::kBowl)].end_offset = {0, kBowlRimM, 0};
  rig.lengths = bone_lengths(rig.bones);
  return rig;
}

}  // namespace motion
