// The bowl-end warp: the bowl ends where it was asked, does not slide while
// it stands, takes the hands along and leaves the body and the heights alone.
#include "core/generate/bowl_end_warp.h"

#include <gtest/gtest.h>

#include <cmath>

namespace motion {
namespace {

constexpr int kLhnd = 11, kRhnd = 12, kBowl = 15;

// 10 frames facing +y (left is -x): the bowl stands for frames 0-2, is
// carried 1 m forward over frames 2-7 and stands again; the hands hold it
// 0.1 m to either side.
FeatureMatrix carry() {
  FeatureMatrix f = FeatureMatrix::Zero(10, 48);
  for (int t = 0; t < 10; ++t) {
    for (int m : {7, 9}) f(t, 3 * m) = -0.15;  // LASI, LPSI: left of the person facing +y
    for (int m : {8, 10}) f(t, 3 * m) = 0.15;
    for (int m = 0; m < 16; ++m) f(t, 3 * m + 2) = 1.0f;
    const float y = t <= 2 ? 0.0f : t >= 7 ? 1.0f : 0.2f * static_cast<float>(t - 2);
    f(t, 3 * kBowl + 1) = y;
    f(t, 3 * kLhnd) = -0.1f;
    f(t, 3 * kLhnd + 1) = y;
    f(t, 3 * kRhnd) = 0.1f;
    f(t, 3 * kRhnd + 1) = y;
  }
  return f;
}

TEST(BowlEndWarpTest, TheBowlEndsWhereItWasAskedWithoutSlidingOnTheTables) {
  FeatureMatrix f = carry();
  const FeatureMatrix before = f;
  ASSERT_NEAR(measure_scene(f, 0)[0], 1.0, 1e-6);  // 1 m forward in the start frame
  // Asked: 1.1 m forward and 0.2 m to the left (lab: y 1.1, x -0.2).
  const BowlEndWarp warp = warp_bowl_end(f, {1.1, 0.2, 0.75, 0.75});
  EXPECT_NEAR(warp.error_m, std::hypot(0.1, 0.2), 1e-6);
  EXPECT_EQ(warp.body_share, 0.0);
  const SceneValues after = measure_scene(f, 0);
  EXPECT_NEAR(after[0], 1.1, 1e-6);
  EXPECT_NEAR(after[1], 0.2, 1e-6);
  for (int t = 0; t <= 2; ++t) {
    EXPECT_FLOAT_EQ(f(t, 3 * kBowl + 1), before(t, 3 * kBowl + 1)) << t;  // still standing: not moved
  }
  EXPECT_NEAR(f(9, 3 * kBowl), -0.2, 1e-6);
  EXPECT_NEAR(f(4, 3 * kBowl), -0.2 * 0.4, 1e-6);  // 40 % of the carry's path by frame 4
  for (int t = 0; t < 10; ++t) {
    for (int a = 0; a < 2; ++a) {
      const float shift = f(t, 3 * kBowl + a) - before(t, 3 * kBowl + a);
      EXPECT_NEAR(f(t, 3 * kLhnd + a) - before(t, 3 * kLhnd + a), shift, 1e-6);
      EXPECT_NEAR(f(t, 3 * kRhnd + a) - before(t, 3 * kRhnd + a), shift, 1e-6);
    }
    for (int m = 0; m < 16; ++m) {
      EXPECT_FLOAT_EQ(f(t, 3 * m + 2), before(t, 3 * m + 2));  // heights unchanged
      if (m == kLhnd || m == kRhnd || m == kBowl) continue;
      EXPECT_FLOAT_EQ(f(t, 3 * m), before(t, 3 * m));
      EXPECT_FLOAT_EQ(f(t, 3 * m + 1), before(t, 3 * m + 1));
    }
  }
}

// Shoulders that walk with the bowl, the hands 0.5 m from them: asked for
// 0.3 m more than the carry gave, arms of 0.52 m cannot take it, so the body
// steps along by the share the arms cannot.
TEST(BowlEndWarpTest, WhatTheArmsCannotReachTheBodyStepsAlong) {
  constexpr int kLsho = 5, kRsho = 6;
  FeatureMatrix f = carry();
  for (int t = 0; t < 10; ++t) {
    const float y = f(t, 3 * kBowl + 1);
    f(t, 3 * kLsho) = -0.15f;
    f(t, 3 * kLsho + 1) = y - 0.3f;
    f(t, 3 * kLsho + 2) = 1.4f;
    f(t, 3 * kRsho) = 0.15f;
    f(t, 3 * kRsho + 1) = y - 0.3f;
    f(t, 3 * kRsho + 2) = 1.4f;
  }
  const FeatureMatrix before = f;
  const std::array<double, 2> reach{0.52, 0.52};
  const BowlEndWarp warp = warp_bowl_end(f, {1.3, 0.0, 0.75, 0.75}, reach);
  EXPECT_GT(warp.body_share, 0.5);  // a multiple of 1/40
  EXPECT_LT(warp.body_share, 1.0);
  EXPECT_NEAR(measure_scene(f, 0)[0], 1.3, 1e-5);
  for (int t = 0; t < 10; ++t) {
    for (int k = 0; k < 2; ++k) {
      const int hand = k == 0 ? kLhnd : kRhnd, shoulder = k == 0 ? kLsho : kRsho;
      const Eigen::Vector3f arm = f.block<1, 3>(t, 3 * hand).transpose() - f.block<1, 3>(t, 3 * shoulder).transpose();
      EXPECT_LE(arm.norm(), 0.52f + 1e-5f) << t;
    }
  }
  // At the end the body has moved by beta of the 0.3 m, the bowl by all of it.
  EXPECT_NEAR(f(9, 3 * kLsho + 1) - before(9, 3 * kLsho + 1), warp.body_share * 0.3, 1e-5);
  // Without a reach the arms take it all.
  FeatureMatrix free = before;
  EXPECT_EQ(warp_bowl_end(free, {1.3, 0.0, 0.75, 0.75}).body_share, 0.0);
}

TEST(BowlEndWarpTest, AStillBowlIsMovedEvenlyAndBadShapesAreRefused) {
  FeatureMatrix f = carry();
  for (int t = 0; t < 10; ++t) f(t, 3 * kBowl + 1) = 0;
  warp_bowl_end(f, {0.9, 0.0, 0.75, 0.75});
  EXPECT_NEAR(measure_scene(f, 0)[0], 0.9, 1e-6);
  EXPECT_NEAR(f(3, 3 * kBowl + 1), 0.9 * 3 / 9.0, 1e-6);
  FeatureMatrix one = FeatureMatrix::Zero(1, 48);
  EXPECT_THROW(warp_bowl_end(one, {}), std::invalid_argument);
  FeatureMatrix narrow = FeatureMatrix::Zero(4, 45);
  EXPECT_THROW(warp_bowl_end(narrow, {}), std::invalid_argument);
}

}  // namespace
}  // namespace motion
