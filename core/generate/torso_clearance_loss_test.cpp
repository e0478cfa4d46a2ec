// The torso clearance loss: hands and a bowl clear of the torso cost nothing,
// a hand 6 cm inside costs 36 cm^2 at each instant the strict check looks at,
// the gradient (first and second order) is right, and steps against it take
// the points out of the torso.
#include "core/generate/torso_clearance_loss.h"

#include <gtest/gtest.h>

#include <random>

#include "core/autograd/engine.h"
#include "core/mocap/naming/markers.h"
#include "core/ops/elementwise.h"
#include "tests/support/gradcheck.h"
#include "tests/support/marker_motions.h"

namespace motion {
namespace {

constexpr int kLsho = 5, kRsho = 6, kLasi = 7, kRasi = 8, kLpsi = 9, kRpsi = 10;
constexpr int kLhnd = 11, kRhnd = 12, kBowl = 15;

// Identity statistics: normalised values are metres.
using testing_support::identity_normalization;

void put(TensorD& x, int64_t b, int64_t t, int m, double px, double py, double pz) {
  const int64_t frames = x.size(1);
  double* p = x.data() + ((b * frames + t) * kFeatureCount + 3 * m);
  p[0] = px;
  p[1] = py;
  p[2] = pz;
}

// A still torso: shoulders 0.4 m apart along x at 1.4 m, the waist markers
// 0.2 m deep along y at 1.0 m (so the box is 0.4 x 0.2 x 0.4 m about the
// z axis), both hands and the bowl 1 m away.
TensorD torso_motion(int64_t batch, int64_t frames) {
  TensorD x = TensorD::zeros({batch, frames, kFeatureCount});
  for (int64_t b = 0; b < batch; ++b) {
    for (int64_t t = 0; t < frames; ++t) {
      put(x, b, t, kLsho, -0.2, 0, 1.4);
      put(x, b, t, kRsho, 0.2, 0, 1.4);
      put(x, b, t, kLasi, -0.15, 0.1, 1.0);
      put(x, b, t, kRasi, 0.15, 0.1, 1.0);
      put(x, b, t, kLpsi, -0.15, -0.1, 1.0);
      put(x, b, t, kRpsi, 0.15, -0.1, 1.0);
      put(x, b, t, kLhnd, -1.0, 0.3, 1.1);
      put(x, b, t, kRhnd, 1.0, 0.3, 1.1);
      put(x, b, t, kBowl, 0, 1.0, 1.1);
    }
  }
  return x;
}

TEST(TorsoClearanceLossTest, HandsAndBowlClearOfTheTorsoCostNothing) {
  EXPECT_DOUBLE_EQ(torso_clearance_loss(torso_motion(2, 4), identity_normalization()).item(), 0.0);
}

TEST(TorsoClearanceLossTest, AHandSixCentimetresInsideCostsItsDepthSquaredAtEveryInstant) {
  TensorD x = torso_motion(1, 2);
  // 5 cm in front of the torso's axis: 6 cm from the grown box's front face
  // (half-depth 10 cm plus the 1 cm clearance).
  for (int64_t t = 0; t < 2; ++t) put(x, 0, t, kLhnd, 0, 0.05, 1.2);
  // Instants: 2 frames and 3 in-between positions, 36 cm^2 each.
  EXPECT_NEAR(torso_clearance_loss(x, identity_normalization()).item(), 5 * 36.0, 1e-9);
  // A hand at 5 mm outside the box is still within the clearance: 0.5 cm deep.
  for (int64_t t = 0; t < 2; ++t) put(x, 0, t, kLhnd, 0, 0.105, 1.2);
  EXPECT_NEAR(torso_clearance_loss(x, identity_normalization()).item(), 5 * 0.25, 1e-9);
}

TEST(TorsoClearanceLossTest, TheBowlCountsWithItsBallAndTheStatisticsAreUndone) {
  TensorD x = torso_motion(1, 2);
  // The bowl 2 cm outside the front face: within its 3 cm ball + 1 cm: 2 cm deep.
  for (int64_t t = 0; t < 2; ++t) put(x, 0, t, kBowl, 0, 0.12, 1.2);
  EXPECT_NEAR(torso_clearance_loss(x, identity_normalization()).item(), 5 * 4.0, 1e-9);
  // The same motion stored with the bowl's y column scaled by 2 about 0.1.
  std::vector<double> mean(kFeatureCount, 0.0), stddev(kFeatureCount, 1.0);
  mean[3 * kBowl + 1] = 0.1;
  stddev[3 * kBowl + 1] = 2.0;
  for (int64_t t = 0; t < 2; ++t) x.data()[t * kFeatureCount + 3 * kBowl + 1] = (0.12 - 0.1) / 2.0;
  EXPECT_NEAR(torso_clearance_loss(x, FeatureNormalization(mean, stddev)).item(), 5 * 4.0, 1e-9);
}

TEST(TorsoClearanceLossTest, AFastPassBetweenTwoFramesIsCaught) {
  TensorD x = torso_motion(1, 2);
  // Frame 0 left of the torso, frame 1 right of it: only the in-between
  // instants (1/4, 1/2, 3/4 of the way) are inside.
  put(x, 0, 0, kRhnd, -0.4, 0.0, 1.2);
  put(x, 0, 1, kRhnd, 0.4, 0.0, 1.2);
  EXPECT_GT(torso_clearance_loss(x, identity_normalization()).item(), 0.0);
}

// The free points (hands, bowl) as the variable, the torso fixed: the loss
// has no gradient through the torso by design.
TensorD with_fixed_torso(const TensorD& free, const TensorD& base) {
  TensorD mask = TensorD::zeros(base.shape());
  for (int64_t i = 0; i < mask.numel(); ++i) {
    const int64_t marker = (i % kFeatureCount) / 3;
    mask.data()[i] = (marker == kLhnd || marker == kRhnd || marker == kBowl) ? 1.0 : 0.0;
  }
  TensorD rest = TensorD::zeros(base.shape());
  for (int64_t i = 0; i < rest.numel(); ++i) rest.data()[i] = base.data()[i] * (1.0 - mask.data()[i]);
  return add(mul_constant(free, mask), rest);
}

TEST(TorsoClearanceLossTest, GradientsFirstAndSecondOrder) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> jitter(-0.005, 0.005);
  TensorD x = torso_motion(2, 3);
  for (int64_t b = 0; b < 2; ++b) {
    for (int64_t t = 0; t < 3; ++t) {
      put(x, b, t, kLhnd, -0.05 + jitter(rng), 0.05 + jitter(rng), 1.2 + jitter(rng));
      put(x, b, t, kBowl, 0.05 + jitter(rng), -0.02 + jitter(rng), 1.3 + jitter(rng));
    }
  }
  const TensorD base = x.clone();
  EXPECT_TRUE(test::gradients_are_correct(
      [base](const std::vector<TensorD>& in) {
        return torso_clearance_loss(with_fixed_torso(in[0], base), identity_normalization());
      },
      {x}));
}

TEST(TorsoClearanceLossTest, StepsAgainstTheGradientTakeTheHandOut) {
  TensorD x = torso_motion(1, 2);
  for (int64_t t = 0; t < 2; ++t) put(x, 0, t, kRhnd, 0.1, 0.02, 1.25);
  const double before = torso_clearance_loss(x, identity_normalization()).item();
  for (int step = 0; step < 50; ++step) {
    TensorD v = x.clone();
    v.set_requires_grad(true);
    const TensorD loss = torso_clearance_loss(v, identity_normalization());
    const TensorD g = grad(std::vector<TensorD>{loss}, std::vector<TensorD>{v})[0];
    for (int64_t i = 0; i < x.numel(); ++i) x.data()[i] -= 1e-4 * g.data()[i];
  }
  EXPECT_GT(before, 0.0);
  EXPECT_NEAR(torso_clearance_loss(x, identity_normalization()).item(), 0.0, 1e-6);
}

TEST(TorsoClearanceLossTest, WrongShapesAreRefused) {
  EXPECT_THROW(torso_clearance_loss(TensorD::zeros({1, 1, kFeatureCount}), identity_normalization()),
               std::invalid_argument);
  EXPECT_THROW(torso_clearance_loss(TensorD::zeros({1, 4, 45}), identity_normalization()), std::invalid_argument);
  EXPECT_THROW(torso_clearance_loss(TensorD::zeros({1, 4, kFeatureCount}), FeatureNormalization()),
               std::invalid_argument);
}

}  // namespace
}  // namespace motion
