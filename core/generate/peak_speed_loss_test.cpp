// The peak speed loss: a marker's peak is the mean over motions of its largest
// smoothed step in cm, motions whose peaks reach the real ones cost nothing, a
// shortfall costs its ratio, the gradient reaches each motion's fastest step
// only, and it is right to first and second order.
#include "core/generate/peak_speed_loss.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/autograd/engine.h"
#include "tests/support/gradcheck.h"
#include "tests/support/marker_motions.h"

namespace motion {
namespace {

using testing_support::identity_normalization;
using testing_support::to_float;

// `count` motions of 5 frames; every marker moves along x 1 cm per frame,
// except for one step of 3 cm from frame 2 to 3.
TensorD walk_with_a_stride(int64_t count) {
  constexpr int64_t kFrames = 5;
  TensorD x = TensorD::zeros({count, kFrames, kFeatureCount});
  const double cm[kFrames] = {0, 1, 2, 5, 6};
  for (int64_t b = 0; b < count; ++b) {
    for (int64_t t = 0; t < kFrames; ++t) {
      for (int m = 0; m < kMarkerCount; ++m) x.data()[(b * kFrames + t) * kFeatureCount + 3 * m] = cm[t] / 100.0;
    }
  }
  return x;
}

MarkerPeak uniform(double p) {
  MarkerPeak m;
  m.fill(p);
  return m;
}

const double kStride = std::sqrt(9.0 + 1e-4);  // the 3 cm step with the still length folded in

TEST(PeakSpeedLossTest, PeakIsTheMeanOfEachMotionsLargestStep) {
  for (double p : marker_peak_step(to_float(walk_with_a_stride(1)), identity_normalization()))
    EXPECT_NEAR(p, kStride, 1e-5);
  // One walking motion and one standing still: (3 cm + 0.01 cm) / 2.
  TensorF two = to_float(walk_with_a_stride(2));
  for (int64_t i = two.numel() / 2; i < two.numel(); ++i) two.data()[i] = 0;
  EXPECT_NEAR(marker_peak_step(two, identity_normalization())[5], (kStride + 0.01) / 2, 1e-5);
  // More motions than one pass takes: the same mean.
  EXPECT_NEAR(marker_peak_step(to_float(walk_with_a_stride(2100)), identity_normalization())[0], kStride, 1e-5);
}

TEST(PeakSpeedLossTest, OnlyTheShortfallBelowTheRealPeakCosts) {
  const TensorD x = walk_with_a_stride(2);
  EXPECT_NEAR(peak_speed_shortfall_loss(x, identity_normalization(), uniform(kStride)).item(), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(peak_speed_shortfall_loss(x, identity_normalization(), uniform(1.0)).item(), 0.0);
  // Real peaks twice as fast on all 16 markers: 16 x (1 - 1/2).
  EXPECT_NEAR(peak_speed_shortfall_loss(x, identity_normalization(), uniform(2 * kStride)).item(), 8.0, 1e-9);
}

TEST(PeakSpeedLossTest, TheGradientReachesTheFastestStepOnly) {
  TensorD x = walk_with_a_stride(1);
  x.set_requires_grad(true);
  backward(peak_speed_shortfall_loss(x, identity_normalization(), uniform(2 * kStride)));
  const double* g = x.grad().data();
  for (int64_t t = 0; t < 5; ++t) {
    const double along_x = g[t * kFeatureCount];
    // d L / d x: the stride's 100 cm per metre over twice its length, so that
    // descending moves frame 2 back and frame 3 on, lengthening the stride.
    if (t == 2) {
      EXPECT_NEAR(along_x, 100.0 * (3.0 / kStride) / (2 * kStride), 1e-6);
    } else if (t == 3) {
      EXPECT_NEAR(along_x, -100.0 * (3.0 / kStride) / (2 * kStride), 1e-6);
    } else {
      EXPECT_EQ(along_x, 0.0) << "frame " << t;
    }
  }
}

TEST(PeakSpeedLossTest, GradientsFirstAndSecondOrder) {
  std::mt19937_64 rng(11);
  const TensorD x = test::random_uniform({2, 4, kFeatureCount}, rng, -0.05, 0.05);
  EXPECT_TRUE(test::gradients_are_correct(
      [](const std::vector<TensorD>& in) {
        return peak_speed_shortfall_loss(in[0], identity_normalization(), uniform(20.0));
      },
      {x}));
}

TEST(PeakSpeedLossTest, BadInputIsRefused) {
  EXPECT_THROW(peak_speed_shortfall_loss(TensorD::zeros({1, 1, kFeatureCount}), identity_normalization(), uniform(1)),
               std::invalid_argument);
  EXPECT_THROW(peak_speed_shortfall_loss(TensorD::zeros({1, 4, 45}), identity_normalization(), uniform(1)),
               std::invalid_argument);
  EXPECT_THROW(peak_speed_shortfall_loss(TensorD::zeros({1, 4, kFeatureCount}), identity_normalization(), uniform(0)),
               std::invalid_argument);
  EXPECT_THROW(marker_peak_step(TensorF::zeros({1, 4, kFeatureCount}), FeatureNormalization()), std::invalid_argument);
  EXPECT_THROW(marker_peak_step(TensorF::zeros({0, 4, kFeatureCount}), identity_normalization()),
               std::invalid_argument);
}

}  // namespace
}  // namespace motion
