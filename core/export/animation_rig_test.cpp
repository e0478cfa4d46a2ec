// The animation rig: forward kinematics of its rest offsets and rotations
// gives back every solver joint; the rest pose is the documented T-pose;
// unfitted frames hold the nearest fitted pose; bad input is refused.
#include "core/export/animation_rig.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/export/export_test_support.h"

namespace motion {
namespace {

using Eigen::Vector3d;

TEST(AnimationRigTest, ForwardKinematicsReproducesTheSolversJoints) {
  const Trial trial = test::simulated_study_trial();
  const Skeleton skeleton = fit_skeleton(trial);
  const AnimationRig rig = make_animation_rig(skeleton, trial.frame_rate_hz);
  ASSERT_EQ(rig.frames, trial.frames);
  ASSERT_EQ(rig.joints.size(), 20u);
  double worst = 0;
  for (int64_t f = 0; f < rig.frames; ++f) {
    const std::vector<Vector3d> positions = rig_joint_positions(rig, f);
    for (std::size_t j = 0; j < rig.joints.size(); ++j) {
      if (!rig.joints[j].joint) continue;
      const Vector3d expected = test::skeleton_joint(skeleton, f, *rig.joints[j].joint);
      worst = std::max(worst, (trial_from_rig(positions[j]) - expected).norm());
    }
  }
  EXPECT_LT(worst, 1e-9);
}

TEST(AnimationRigTest, RestPoseIsATPoseFacingPlusZWithYUp) {
  const AnimationRig rig = make_animation_rig(fit_skeleton(test::simulated_study_trial()), 100);
  const auto offset = [&](const char* name) { return rig.joints[static_cast<std::size_t>(rig.index_of(name))].offset; };
  EXPECT_GT(offset("left_hand").x(), 0.2);  // forearm along +X
  EXPECT_NEAR(offset("left_hand").y(), 0, 1e-12);
  EXPECT_LT(offset("right_hand").x(), -0.2);
  EXPECT_LT(offset("left_knee").y(), -0.3);  // thigh straight down
  EXPECT_GT(offset("thorax").y(), 0.2);      // spine straight up
  EXPECT_GT(offset("left_hip").x(), 0.05);   // the left hip on +X
  EXPECT_GT(offset("left_toe").z(), 0.05);   // the foot forward
  EXPECT_EQ(rig.joints[0].name, "pelvis");
  EXPECT_EQ(rig.joints[0].parent, -1);
  EXPECT_EQ(rig.joints[static_cast<std::size_t>(rig.index_of("left_elbow"))].parent, rig.index_of("left_shoulder"));
  EXPECT_EQ(rig.index_of("no_such_joint"), -1);
}

TEST(AnimationRigTest, AxisConversionIsARotationAboutX) {
  const Vector3d p(1, 2, 3);
  EXPECT_EQ(rig_from_trial(p), Vector3d(1, 3, -2));
  EXPECT_EQ(trial_from_rig(rig_from_trial(p)), p);
}

TEST(AnimationRigTest, UnfittedFramesHoldTheNearestFittedPose) {
  Skeleton skeleton = fit_skeleton(test::simulated_study_trial());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const std::size_t f : {std::size_t{0}, std::size_t{1}, std::size_t{5}}) skeleton.joints[f][0].x() = nan;
  const AnimationRig rig = make_animation_rig(skeleton, 100);
  const auto root = [&](std::size_t f) { return rig.root_positions[f]; };
  EXPECT_EQ(root(0), root(2));
  EXPECT_EQ(root(1), root(2));
  EXPECT_EQ(root(5), root(4));  // a tie goes to the earlier frame
}

TEST(AnimationRigTest, RefusesABadRateAndASkeletonWithoutFittedFrames) {
  Skeleton skeleton = fit_skeleton(test::simulated_study_trial());
  EXPECT_THROW(make_animation_rig(skeleton, 0), std::invalid_argument);
  EXPECT_THROW(make_animation_rig(skeleton, std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  for (auto& joints : skeleton.joints) joints[0].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(make_animation_rig(skeleton, 100), std::invalid_argument);
  EXPECT_THROW(make_animation_rig(Skeleton{}, 100), std::invalid_argument);
}

}  // namespace
}  // namespace motion
