// The foot-contact loss: still planted toes cost nothing, a planted toe
// sliding 1 cm per step costs 1 cm^2, a lifted toe's motion is free (and, with
// a step limit, a fast toe's near the floor), a soft plant weight lets a
// moving toe lower the loss by rising, and the gradient (first and second
// order) is right.
#include "core/generate/foot_contact_loss.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/autograd/engine.h"
#include "core/mocap/naming/markers.h"
#include "tests/support/gradcheck.h"
#include "tests/support/marker_motions.h"

namespace motion {
namespace {

constexpr int kLeftToe = 13, kRightToe = 14;

// Identity statistics: normalised values are metres.
using testing_support::identity_normalization;

TensorD still_motion(int64_t frames) {
  TensorD x = TensorD::zeros({1, frames, kFeatureCount});
  for (int64_t t = 0; t < frames; ++t) {
    x.data()[t * kFeatureCount + 3 * kLeftToe + 2] = 0.04;
    x.data()[t * kFeatureCount + 3 * kRightToe + 2] = 0.04;
  }
  return x;
}

TEST(FootContactLossTest, StillPlantedToesCostNothing) {
  EXPECT_DOUBLE_EQ(foot_contact_loss(still_motion(6), identity_normalization()).item(), 0.0);
}

TEST(FootContactLossTest, APlantedToeSlidingOneCentimetrePerStepCostsOneSquareCentimetre) {
  TensorD x = still_motion(5);
  for (int64_t t = 0; t < 5; ++t) x.data()[t * kFeatureCount + 3 * kLeftToe + 0] = 0.01 * static_cast<double>(t);
  // 4 planted steps per toe: left 1 cm^2 each, right 0; the mean over 8 steps.
  EXPECT_NEAR(foot_contact_loss(x, identity_normalization()).item(), 0.5, 1e-12);
}

TEST(FootContactLossTest, ALiftedToesMotionIsFreeAndTheStatisticsAreUndone) {
  TensorD x = still_motion(4);
  for (int64_t t = 2; t < 4; ++t) {
    x.data()[t * kFeatureCount + 3 * kRightToe + 2] = 0.2;                           // lifted
    x.data()[t * kFeatureCount + 3 * kRightToe + 1] = 0.3 * static_cast<double>(t);  // moving forward
  }
  // Right toe: only step 0 -> 1 is planted (still); left: three still steps.
  EXPECT_DOUBLE_EQ(foot_contact_loss(x, identity_normalization()).item(), 0.0);
  // With a column scale of 2 (std 0.5 on the left toe's x), 1 normalised unit is 0.5 m.
  std::vector<double> std(kFeatureCount, 1.0);
  std[3 * kLeftToe] = 0.5;
  TensorD y = still_motion(2);
  y.data()[1 * kFeatureCount + 3 * kLeftToe] = 0.02;
  // 0.02 * 0.5 m = 1 cm on the left's one planted step; the right's step still: mean 0.5.
  EXPECT_NEAR(foot_contact_loss(y, FeatureNormalization(std::vector<double>(kFeatureCount, 0.0), std)).item(), 0.5,
              1e-12);
}

TEST(FootContactLossTest, WithAStepLimitAFastToeNearTheFloorSwingsAndASlowOneGlides) {
  // Left toe 3 cm per step, right toe 10 cm per step, both at the floor.
  TensorD x = still_motion(3);
  for (int64_t t = 0; t < 3; ++t) {
    x.data()[t * kFeatureCount + 3 * kLeftToe + 0] = 0.03 * static_cast<double>(t);
    x.data()[t * kFeatureCount + 3 * kRightToe + 1] = 0.10 * static_cast<double>(t);
  }
  // No limit: all 4 steps planted, (2 * 9 + 2 * 100) / 4.
  EXPECT_NEAR(foot_contact_loss(x, identity_normalization()).item(), 54.5, 1e-9);
  // Under 6 cm: only the left's 2 steps are planted, 9 cm^2 each.
  EXPECT_NEAR(foot_contact_loss(x, identity_normalization(), 6.0).item(), 9.0, 1e-9);
  // Under 2 cm: nothing is planted.
  EXPECT_DOUBLE_EQ(foot_contact_loss(x, identity_normalization(), 2.0).item(), 0.0);
  EXPECT_THROW(foot_contact_loss(x, identity_normalization(), -1.0), std::invalid_argument);
  EXPECT_THROW(foot_contact_loss(x, identity_normalization(), std::nan("")), std::invalid_argument);
}

TEST(FootContactLossTest, ASoftPlantWeighsAStepByItsToesHeightAndRisingLowersTheLoss) {
  // Left toe slides 1 cm per step; its frame 2 is 1 cm above its lowest.
  TensorD x = still_motion(3);
  for (int64_t t = 0; t < 3; ++t) x.data()[t * kFeatureCount + 3 * kLeftToe + 0] = 0.01 * static_cast<double>(t);
  x.data()[2 * kFeatureCount + 3 * kLeftToe + 2] += 0.01;
  // Lift 2 cm: r = 1, 1, 0.5; left steps weigh 1 and 0.5, right steps 1 and 1.
  // sum w d^2 = 1 + 0.5 (left), sum w = 1.5 + 2.
  EXPECT_NEAR(foot_contact_loss(x, identity_normalization(), 0.0, 2.0).item(), 1.5 / 3.5, 1e-12);
  // The hard mask counts both left steps (within 2 cm): (1 + 1) / 4.
  EXPECT_NEAR(foot_contact_loss(x, identity_normalization()).item(), 0.5, 1e-12);
  // The gradient on the sliding toe's height of frame 1 is negative with the
  // soft weight (rising lowers the loss) and zero with the constant mask.
  const auto height_gradient = [&](double lift_cm) {
    TensorD y = x.clone();
    y.set_requires_grad(true);
    backward(foot_contact_loss(y, identity_normalization(), 0.0, lift_cm));
    return y.grad().data()[1 * kFeatureCount + 3 * kLeftToe + 2];
  };
  EXPECT_LT(height_gradient(2.0), 0.0);
  EXPECT_DOUBLE_EQ(height_gradient(0.0), 0.0);
  EXPECT_THROW(foot_contact_loss(x, identity_normalization(), 0.0, -1.0), std::invalid_argument);
}

TEST(FootContactLossTest, GradientsFirstAndSecondOrder) {
  std::mt19937_64 rng(2);
  TensorD x = test::random_uniform({2, 4, kFeatureCount}, rng, -0.01, 0.01);  // every step planted
  EXPECT_TRUE(test::gradients_are_correct(
      [](const std::vector<TensorD>& in) { return foot_contact_loss(in[0], identity_normalization()); }, {x}));
  // With a step limit above every step of x (under 2 cm), the same steps are planted.
  EXPECT_TRUE(test::gradients_are_correct(
      [](const std::vector<TensorD>& in) { return foot_contact_loss(in[0], identity_normalization(), 5.0); }, {x}));
  // A soft plant weight over 5 cm: every frame's r lies in (0.6, 1].
  EXPECT_TRUE(test::gradients_are_correct(
      [](const std::vector<TensorD>& in) { return foot_contact_loss(in[0], identity_normalization(), 0.0, 5.0); },
      {x}));
  EXPECT_TRUE(test::gradients_are_correct(
      [](const std::vector<TensorD>& in) { return foot_contact_loss(in[0], identity_normalization(), 5.0, 5.0); },
      {x}));
}

TEST(FootContactLossTest, WrongShapesAreRefused) {
  EXPECT_THROW(foot_contact_loss(TensorD::zeros({1, 1, kFeatureCount}), identity_normalization()),
               std::invalid_argument);
  EXPECT_THROW(foot_contact_loss(TensorD::zeros({1, 4, 45}), identity_normalization()), std::invalid_argument);
  EXPECT_THROW(foot_contact_loss(TensorD::zeros({1, 4, kFeatureCount}), FeatureNormalization()), std::invalid_argument);
}

}  // namespace
}  // namespace motion
