// The humanoid rig: the 23 named bones and their hierarchy, a T-pose on the
// floor facing +Z, lengths proportional to the body height only.
#include "core/animation/humanoid_rig.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace motion {
namespace {

using B = HumanoidBone;

TEST(HumanoidRigTest, HasTheTwentyThreeNamedBonesParentsFirst) {
  const HumanoidRig rig = make_humanoid_rig(1.75);
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"root", ""},
      {"hips", "root"},
      {"spine", "hips"},
      {"chest", "spine"},
      {"neck", "chest"},
      {"head", "neck"},
      {"leftShoulder", "chest"},
      {"leftUpperArm", "leftShoulder"},
      {"leftLowerArm", "leftUpperArm"},
      {"leftHand", "leftLowerArm"},
      {"rightShoulder", "chest"},
      {"rightUpperArm", "rightShoulder"},
      {"rightLowerArm", "rightUpperArm"},
      {"rightHand", "rightLowerArm"},
      {"leftUpperLeg", "hips"},
      {"leftLowerLeg", "leftUpperLeg"},
      {"leftFoot", "leftLowerLeg"},
      {"leftToes", "leftFoot"},
      {"rightUpperLeg", "hips"},
      {"rightLowerLeg", "rightUpperLeg"},
      {"rightFoot", "rightLowerLeg"},
      {"rightToes", "rightFoot"},
      {"bowl", "root"},
  };
  ASSERT_EQ(rig.bones.size(), expected.size());
  for (std::size_t b = 0; b < expected.size(); ++b) {
    EXPECT_EQ(rig.bones[b].name, expected[b].first);
    const int parent = rig.bones[b].parent;
    EXPECT_LT(parent, static_cast<int>(b));
    EXPECT_EQ(parent < 0 ? std::string() : rig.bones[static_cast<std::size_t>(parent)].name, expected[b].second);
    EXPECT_EQ(humanoid_bone_name(static_cast<B>(b)), expected[b].first);
  }
  EXPECT_TRUE(rig.bone(B::kRoot).translates && rig.bone(B::kHips).translates && rig.bone(B::kBowl).translates);
  EXPECT_FALSE(rig.bone(B::kLeftHand).translates);
}

TEST(HumanoidRigTest, RestPoseIsATPoseOnTheFloorFacingPlusZ) {
  const double h = 1.75;
  const HumanoidRig rig = make_humanoid_rig(h);
  EXPECT_NEAR(rig.rest_position(B::kHips).y(), 0.530 * h, 1e-12);
  EXPECT_NEAR(rig.rest_position(B::kHead).y() + rig.bone(B::kHead).end_offset.y(), h, 1e-12);
  // Arms straight out along +-X at shoulder height, left on +X.
  const Eigen::Vector3d left_hand = rig.rest_position(B::kLeftHand), right_hand = rig.rest_position(B::kRightHand);
  EXPECT_GT(left_hand.x(), 0.5);
  EXPECT_NEAR(left_hand.x(), -right_hand.x(), 1e-12);
  EXPECT_NEAR(left_hand.y(), rig.rest_position(B::kLeftUpperArm).y(), 1e-12);
  // Legs straight down, the ankle at 0.039 H, the toes forward (+Z) near the floor.
  EXPECT_NEAR(rig.rest_position(B::kLeftFoot).y(), 0.039 * h, 1e-12);
  EXPECT_NEAR(rig.rest_position(B::kLeftFoot).x(), rig.rest_position(B::kLeftUpperLeg).x(), 1e-12);
  EXPECT_GT(rig.rest_position(B::kLeftToes).z(), 0.1);
  EXPECT_GE(rig.rest_position(B::kLeftToes).y(), 0);
  EXPECT_NEAR(rig.length(B::kLeftUpperArm), 0.186 * h, 1e-12);
  EXPECT_NEAR(rig.length(B::kLeftLowerArm), 0.146 * h, 1e-12);
  EXPECT_NEAR(rig.length(B::kLeftHand), 0.108 * h, 1e-12);
  EXPECT_NEAR(rig.length(B::kLeftUpperLeg), (0.530 - 0.285) * h, 1e-12);
  EXPECT_NEAR(rig.length(B::kLeftLowerLeg), (0.285 - 0.039) * h, 1e-12);
}

TEST(HumanoidRigTest, SameHeightGivesBitIdenticalBonesAndLengthsScaleWithHeight) {
  const HumanoidRig a = make_humanoid_rig(1.80), b = make_humanoid_rig(1.80), small = make_humanoid_rig(1.50);
  for (std::size_t i = 0; i < a.bones.size(); ++i) {
    EXPECT_EQ(a.bones[i].rest_offset, b.bones[i].rest_offset);
    EXPECT_EQ(a.bones[i].end_offset, b.bones[i].end_offset);
    if (i == bone_index(B::kBowl)) continue;  // the prop has the same size for every body
    EXPECT_NEAR((a.bones[i].rest_offset * (1.50 / 1.80) - small.bones[i].rest_offset).norm(), 0, 1e-12);
  }
}

TEST(HumanoidRigTest, RefusesHeightsOutsideItsRange) {
  EXPECT_THROW(make_humanoid_rig(1.44), std::invalid_argument);
  EXPECT_THROW(make_humanoid_rig(2.06), std::invalid_argument);
  EXPECT_THROW(make_humanoid_rig(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  EXPECT_NO_THROW(make_humanoid_rig(1.45));
  EXPECT_NO_THROW(make_humanoid_rig(2.05));
}

}  // namespace
}  // namespace motion
