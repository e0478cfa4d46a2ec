// The speed loss: a marker's step is its mean smoothed step length in cm,
// motions no faster than the real ones cost nothing, an excess costs its
// ratio, and the gradient (first and second order) is right, also where a
// marker stands still.
#include "core/generate/speed_loss.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tests/support/gradcheck.h"
#include "tests/support/marker_motions.h"

namespace motion {
namespace {

using testing_support::identity_normalization;
using testing_support::to_float;

// Every marker moves along x by `cm` centimetres per frame.
TensorD walk(int64_t frames, double cm) {
  TensorD x = TensorD::zeros({1, frames, kFeatureCount});
  for (int64_t t = 0; t < frames; ++t) {
    for (int m = 0; m < kMarkerCount; ++m) x.data()[t * kFeatureCount + 3 * m] = cm * static_cast<double>(t) / 100.0;
  }
  return x;
}

MarkerStep uniform(double s) {
  MarkerStep m;
  m.fill(s);
  return m;
}

TEST(SpeedLossTest, StepIsTheMeanStepLengthInCentimetres) {
  // 2 cm per frame on x, with the still length 0.01 cm folded in.
  for (double s : marker_step(to_float(walk(5, 2.0)), identity_normalization()))
    EXPECT_NEAR(s, std::sqrt(4.0 + 1e-4), 1e-4);
  // A marker that stands still has the still length; the stddev undoes the normalisation.
  EXPECT_NEAR(marker_step(TensorF::zeros({2, 3, kFeatureCount}), identity_normalization())[0], 0.01, 1e-9);
  std::vector<double> sd(kFeatureCount, 2.0);
  const FeatureNormalization doubled(std::vector<double>(kFeatureCount, 0.0), sd);
  EXPECT_NEAR(marker_step(to_float(walk(5, 2.0)), doubled)[3], std::sqrt(16.0 + 1e-4), 1e-4);
}

TEST(SpeedLossTest, OnlyTheExcessOverTheRealStepCosts) {
  const TensorD x = walk(5, 2.0);
  const double step = std::sqrt(4.0 + 1e-4);
  EXPECT_NEAR(speed_excess_loss(x, identity_normalization(), uniform(step)).item(), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(speed_excess_loss(x, identity_normalization(), uniform(10.0)).item(), 0.0);
  // Twice as fast as real on all 16 markers: 16 x (2 - 1).
  EXPECT_NEAR(speed_excess_loss(x, identity_normalization(), uniform(step / 2)).item(), 16.0, 1e-9);
}

TEST(SpeedLossTest, GradientsFirstAndSecondOrder) {
  std::mt19937_64 rng(7);
  const TensorD x = test::random_uniform({2, 4, kFeatureCount}, rng, -0.05, 0.05);
  EXPECT_TRUE(test::gradients_are_correct(
      [](const std::vector<TensorD>& in) { return speed_excess_loss(in[0], identity_normalization(), uniform(0.5)); },
      {x}));
  // Markers standing still: the smoothed length keeps the gradient finite. Its
  // curvature there is 1 / e, so the finite differences take a smaller step.
  const TensorD still = TensorD::zeros({1, 3, kFeatureCount});
  const test::GradcheckResult at_rest = test::check_first_and_second_order(
      [](const std::vector<TensorD>& in) { return speed_excess_loss(in[0], identity_normalization(), uniform(0.005)); },
      {still}, {.eps = 1e-9});
  EXPECT_TRUE(at_rest.ok) << at_rest.message;
}

TEST(SpeedLossTest, BadInputIsRefused) {
  EXPECT_THROW(speed_excess_loss(TensorD::zeros({1, 1, kFeatureCount}), identity_normalization(), uniform(1)),
               std::invalid_argument);
  EXPECT_THROW(speed_excess_loss(TensorD::zeros({1, 4, 45}), identity_normalization(), uniform(1)),
               std::invalid_argument);
  EXPECT_THROW(speed_excess_loss(TensorD::zeros({1, 4, kFeatureCount}), identity_normalization(), uniform(0)),
               std::invalid_argument);
  EXPECT_THROW(marker_step(TensorF::zeros({1, 4, kFeatureCount}), FeatureNormalization()), std::invalid_argument);
}

}  // namespace
}  // namespace motion
