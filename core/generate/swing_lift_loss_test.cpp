// The swing-lift loss: still toes and toes that move lifted cost nothing, a
// toe gliding at the floor costs the lift it lacks squared, a step counts its
// higher end, and the gradient (first and second order) is right.
#include "core/generate/swing_lift_loss.h"

#include <gtest/gtest.h>

#include <random>

#include "core/mocap/naming/markers.h"
#include "tests/support/gradcheck.h"
#include "tests/support/marker_motions.h"

namespace motion {
namespace {

constexpr int kLeftToe = 13, kRightToe = 14;

using testing_support::identity_normalization;

double& at(TensorD& x, int64_t t, int marker, int axis) { return x.data()[t * kFeatureCount + 3 * marker + axis]; }

TensorD still_motion(int64_t frames) {
  TensorD x = TensorD::zeros({1, frames, kFeatureCount});
  for (int64_t t = 0; t < frames; ++t) at(x, t, kLeftToe, 2) = at(x, t, kRightToe, 2) = 0.04;
  return x;
}

TEST(SwingLiftLossTest, StillToesCostNothing) {
  EXPECT_DOUBLE_EQ(swing_lift_loss(still_motion(5), identity_normalization()).item(), 0.0);
}

TEST(SwingLiftLossTest, AToeGlidingAtTheFloorCostsTheLiftItLacksSquared) {
  TensorD x = still_motion(4);
  for (int64_t t = 0; t < 4; ++t) at(x, t, kLeftToe, 0) = 0.03 * static_cast<double>(t);
  // Three moving steps of the left toe, each 2.5 cm short; the still right toe's steps do not count.
  EXPECT_NEAR(swing_lift_loss(x, identity_normalization()).item(), 6.25, 1e-9);
  // Lifted 1 cm after its first frame: 1.5 cm short on each step's higher end.
  for (int64_t t = 1; t < 4; ++t) at(x, t, kLeftToe, 2) += 0.01;
  EXPECT_NEAR(swing_lift_loss(x, identity_normalization()).item(), 2.25, 1e-9);
  // Lifted 5 cm: the take-off step counts its higher end, so nothing is owed.
  for (int64_t t = 1; t < 4; ++t) at(x, t, kLeftToe, 2) += 0.04;
  EXPECT_DOUBLE_EQ(swing_lift_loss(x, identity_normalization()).item(), 0.0);
}

TEST(SwingLiftLossTest, ASlowToeIsNotMovingAndTheStatisticsAreUndone) {
  TensorD x = still_motion(3);
  for (int64_t t = 0; t < 3; ++t) at(x, t, kRightToe, 1) = 0.01 * static_cast<double>(t);  // 1 cm per step
  EXPECT_DOUBLE_EQ(swing_lift_loss(x, identity_normalization()).item(), 0.0);
  // With the right toe's y column scaled by 2 (std 2), the same values are 2 cm steps: moving, 2.5 cm short.
  std::vector<double> std(kFeatureCount, 1.0);
  std[3 * kRightToe + 1] = 2.0;
  EXPECT_NEAR(swing_lift_loss(x, FeatureNormalization(std::vector<double>(kFeatureCount, 0.0), std)).item(), 6.25,
              1e-9);
}

TEST(SwingLiftLossTest, GradientsFirstAndSecondOrder) {
  std::mt19937_64 rng(3);
  TensorD x = test::random_uniform({2, 4, kFeatureCount}, rng, -0.01, 0.01);  // heights within 2 cm
  for (int64_t i = 0; i < 2 * 4; ++i) {
    for (int m : {kLeftToe, kRightToe}) x.data()[i * kFeatureCount + 3 * m] += 0.05 * static_cast<double>(i % 4);
  }
  EXPECT_TRUE(test::gradients_are_correct(
      [](const std::vector<TensorD>& in) { return swing_lift_loss(in[0], identity_normalization()); }, {x}));
}

TEST(SwingLiftLossTest, WrongShapesAreRefused) {
  EXPECT_THROW(swing_lift_loss(TensorD::zeros({1, 1, kFeatureCount}), identity_normalization()), std::invalid_argument);
  EXPECT_THROW(swing_lift_loss(TensorD::zeros({1, 4, 45}), identity_normalization()), std::invalid_argument);
  EXPECT_THROW(swing_lift_loss(TensorD::zeros({1, 4, kFeatureCount}), FeatureNormalization()), std::invalid_argument);
}

}  // namespace
}  // namespace motion
