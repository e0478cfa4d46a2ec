// Two-bone IK: exact on reachable targets with the bone lengths kept, the
// middle joint towards the pole, straight beyond reach, short of targets
// nearer than the hinge limit, and rotations that carry the rest bones.
#include "core/animation/two_bone_ik.h"

#include <gtest/gtest.h>

#include <numbers>
#include <stdexcept>

namespace motion {
namespace {

using Eigen::Vector3d;

constexpr double kPi = std::numbers::pi;

TwoBoneChain leg() { return {0.43, 0.43, 135 * kPi / 180, -Vector3d::UnitY(), Vector3d::UnitZ()}; }

TEST(TwoBoneIkTest, ReachesAReachableTargetWithBothLengthsKeptAndBendsTowardsThePole) {
  const Vector3d hip(0.1, 0.9, 0), ankle(0.15, 0.2, 0.1), pole(0, 0, 1);
  const TwoBonePose p = solve_two_bone(leg(), hip, ankle, pole);
  EXPECT_NEAR((p.end - ankle).norm(), 0, 1e-12);
  EXPECT_NEAR((p.middle - hip).norm(), 0.43, 1e-12);
  EXPECT_NEAR((p.end - p.middle).norm(), 0.43, 1e-12);
  const Vector3d u = (ankle - hip).normalized();
  EXPECT_GT((p.middle - hip - (p.middle - hip).dot(u) * u).dot(pole), 0.05);  // the knee forward
  // The rotations carry the rest bones onto the solved ones.
  EXPECT_NEAR((p.upper * (-Vector3d::UnitY()) * 0.43 - (p.middle - hip)).norm(), 0, 1e-9);
  EXPECT_NEAR((p.lower * (-Vector3d::UnitY()) * 0.43 - (p.end - p.middle)).norm(), 0, 1e-9);
  // Both bones turn about one hinge: the lower relative to the upper is a rotation about the hinge axis.
  const Eigen::AngleAxisd relative(p.upper.inverse() * p.lower);
  EXPECT_NEAR(std::abs(relative.axis().dot(Vector3d::UnitX())), 1, 1e-9);
  EXPECT_NEAR(relative.angle(), p.flexion_rad, 1e-9);
}

TEST(TwoBoneIkTest, AStraightRestTargetGivesTheIdentity) {
  const TwoBonePose p = solve_two_bone(leg(), Vector3d::Zero(), Vector3d(0, -0.86, 0), Vector3d::UnitZ());
  EXPECT_NEAR(p.upper.angularDistance(Eigen::Quaterniond::Identity()), 0, 1e-6);
  EXPECT_NEAR(p.lower.angularDistance(Eigen::Quaterniond::Identity()), 0, 1e-6);
  EXPECT_NEAR(p.flexion_rad, 0, 1e-6);
}

TEST(TwoBoneIkTest, ATargetBeyondReachLeavesTheChainStraightTowardsIt) {
  const TwoBonePose p = solve_two_bone(leg(), Vector3d::Zero(), Vector3d(0, -2, 0.5), Vector3d::UnitZ());
  EXPECT_NEAR(p.flexion_rad, 0, 1e-9);
  EXPECT_NEAR(p.end.norm(), 0.86, 1e-12);
  EXPECT_NEAR(p.end.normalized().dot(Vector3d(0, -2, 0.5).normalized()), 1, 1e-12);
}

TEST(TwoBoneIkTest, ATargetNearerThanTheLimitAllowsLeavesTheHingeAtItsLimit) {
  const TwoBonePose p = solve_two_bone(leg(), Vector3d::Zero(), Vector3d(0, -0.05, 0), Vector3d::UnitZ());
  EXPECT_NEAR(p.flexion_rad, 135 * kPi / 180, 1e-9);
  EXPECT_GT(p.end.norm(), 0.05);
}

TEST(TwoBoneIkTest, RefusesBadChains) {
  TwoBoneChain c = leg();
  c.upper_length = 0;
  EXPECT_THROW(solve_two_bone(c, Vector3d::Zero(), Vector3d::UnitX(), Vector3d::UnitZ()), std::invalid_argument);
  c = leg();
  c.max_flexion_rad = kPi;
  EXPECT_THROW(solve_two_bone(c, Vector3d::Zero(), Vector3d::UnitX(), Vector3d::UnitZ()), std::invalid_argument);
}

}  // namespace
}  // namespace motion
