// The roughness loss: a marker's roughness is its mean squared second
// difference in cm^2, motions no rougher than the real ones cost nothing, an
// excess costs its ratio, and the gradient (first and second order) is right.
#include "core/generate/roughness_loss.h"

#include <gtest/gtest.h>

#include <random>

#include "tests/support/gradcheck.h"
#include "tests/support/marker_motions.h"

namespace motion {
namespace {

using testing_support::identity_normalization;
using testing_support::to_float;

// Every coordinate of every marker zig-zags by +-`cm` centimetres about 0.
TensorD zigzag(int64_t frames, double cm) {
  TensorD x = TensorD::zeros({1, frames, kFeatureCount});
  for (int64_t t = 0; t < frames; ++t) {
    for (int c = 0; c < kFeatureCount; ++c) x.data()[t * kFeatureCount + c] = (t % 2 ? cm : -cm) / 100.0;
  }
  return x;
}

MarkerRoughness uniform(double r) {
  MarkerRoughness m;
  m.fill(r);
  return m;
}

TEST(RoughnessLossTest, RoughnessIsTheMeanSquaredSecondDifferenceInSquareCentimetres) {
  // A zig-zag of +-1 cm: second differences of 4 cm on each axis, 3 x 16 cm^2.
  const TensorD x = zigzag(5, 1.0);
  const MarkerRoughness r = marker_roughness(to_float(x), identity_normalization());
  for (double v : r) EXPECT_NEAR(v, 48.0, 1e-4);
  // A straight line at constant speed is not rough.
  TensorF line = TensorF::zeros({1, 4, kFeatureCount});
  for (int64_t t = 0; t < 4; ++t) line.data()[t * kFeatureCount] = 0.1f * static_cast<float>(t);
  EXPECT_NEAR(marker_roughness(line, identity_normalization())[0], 0.0, 1e-6);
}

TEST(RoughnessLossTest, OnlyTheExcessOverTheRealRoughnessCosts) {
  const TensorD x = zigzag(5, 1.0);  // 48 cm^2 on every marker
  EXPECT_DOUBLE_EQ(roughness_excess_loss(x, identity_normalization(), uniform(48.0)).item(), 0.0);
  EXPECT_DOUBLE_EQ(roughness_excess_loss(x, identity_normalization(), uniform(100.0)).item(), 0.0);
  // Twice as rough as real on all 16 markers: 16 x (2 - 1).
  EXPECT_NEAR(roughness_excess_loss(x, identity_normalization(), uniform(24.0)).item(), 16.0, 1e-9);
}

TEST(RoughnessLossTest, GradientsFirstAndSecondOrder) {
  std::mt19937_64 rng(5);
  const TensorD x = test::random_uniform({2, 4, kFeatureCount}, rng, -0.05, 0.05);
  EXPECT_TRUE(test::gradients_are_correct(
      [](const std::vector<TensorD>& in) {
        return roughness_excess_loss(in[0], identity_normalization(), uniform(1.0));
      },
      {x}));
}

TEST(RoughnessLossTest, BadInputIsRefused) {
  EXPECT_THROW(roughness_excess_loss(TensorD::zeros({1, 2, kFeatureCount}), identity_normalization(), uniform(1)),
               std::invalid_argument);
  EXPECT_THROW(roughness_excess_loss(TensorD::zeros({1, 4, 45}), identity_normalization(), uniform(1)),
               std::invalid_argument);
  EXPECT_THROW(roughness_excess_loss(TensorD::zeros({1, 4, kFeatureCount}), identity_normalization(), uniform(0)),
               std::invalid_argument);
  EXPECT_THROW(marker_roughness(TensorF::zeros({1, 4, kFeatureCount}), FeatureNormalization()), std::invalid_argument);
}

}  // namespace
}  // namespace motion
