// The polyphase form of a convolution over an input upsampled x2: the same
// values as the direct form on every geometry it covers, the weights'
// transform and its adjoint agree, the gradients are right to second order,
// and geometries without the form are refused.
#include "core/ops/polyphase_conv1d.h"

#include <gtest/gtest.h>

#include <random>

#include "core/ops/conv1d.h"
#include "core/ops/elementwise.h"
#include "core/ops/reduction.h"
#include "tests/support/gradcheck.h"

namespace motion {
namespace {

using test::random_uniform;
using Inputs = std::vector<TensorD>;

TEST(PolyphaseConv1dTest, EqualsTheDirectFormWhereverItFits) {
  int covered = 0;
  for (const int64_t kernel : {1, 2, 3, 4, 5, 7}) {
    for (int64_t padding = 0; padding <= 3; ++padding) {
      for (const int64_t length : {1, 2, 4, 5, 8}) {
        if (!polyphase_fits(kernel, padding, length)) continue;
        ++covered;
        std::mt19937_64 rng(static_cast<uint64_t>(kernel * 100 + padding * 10 + length));
        const TensorD x = random_uniform({2, 3, length}, rng);
        const TensorD w = random_uniform({4, 3, kernel}, rng);
        const TensorD direct = conv1d(x, w, Conv1dOptions{1, padding, 1, 2});
        const TensorD polyphase = conv1d_upsampled2(x, w, padding);
        ASSERT_EQ(polyphase.shape(), direct.shape()) << kernel << " " << padding << " " << length;
        EXPECT_LT(test::max_abs_difference(polyphase, direct), 1e-12) << kernel << " " << padding << " " << length;
      }
    }
  }
  EXPECT_GE(covered, 20);
  EXPECT_TRUE(polyphase_fits(5, 2, 4));   // the generator's
  EXPECT_TRUE(polyphase_fits(5, 3, 4));   // any odd kernel with an output
  EXPECT_FALSE(polyphase_fits(4, 1, 4));  // an even kernel: an odd direct output length
  EXPECT_FALSE(polyphase_fits(9, 0, 4));  // no output
}

TEST(PolyphaseConv1dTest, TheGeneratorsKernelTakesThreeTapsPerPhase) {
  std::mt19937_64 rng(3);
  const TensorD w = random_uniform({2, 1, 5}, rng);
  const TensorD p = polyphase_weights(w, 2);
  ASSERT_EQ(p.shape(), (Shape{4, 1, 3}));
  const double* a = w.data();
  // Phase 0 (even steps): x[s-1] (w0 + w1), x[s] (w2 + w3), x[s+1] w4; phase 1: w0, w1 + w2, w3 + w4.
  EXPECT_DOUBLE_EQ(p.data()[0], a[0] + a[1]);
  EXPECT_DOUBLE_EQ(p.data()[1], a[2] + a[3]);
  EXPECT_DOUBLE_EQ(p.data()[2], a[4]);
  EXPECT_DOUBLE_EQ(p.data()[6], a[0]);
  EXPECT_DOUBLE_EQ(p.data()[7], a[1] + a[2]);
  EXPECT_DOUBLE_EQ(p.data()[8], a[3] + a[4]);
}

TEST(PolyphaseConv1dTest, TheAdjointIsTheTransformsTranspose) {
  std::mt19937_64 rng(4);
  const TensorD w = random_uniform({3, 2, 5}, rng);
  const TensorD g = random_uniform({6, 2, 3}, rng);
  const double lhs = sum(mul(polyphase_weights(w, 2), g)).item();
  const double rhs = sum(mul(w, polyphase_weights_adjoint(g, 5, 2))).item();
  EXPECT_NEAR(lhs, rhs, 1e-12);
}

TEST(PolyphaseConv1dTest, GradientsFirstAndSecondOrder) {
  std::mt19937_64 rng(5);
  const TensorD x = random_uniform({2, 3, 4}, rng);
  const TensorD w = random_uniform({2, 3, 5}, rng);
  EXPECT_TRUE(test::gradients_are_correct([](const Inputs& in) { return conv1d_upsampled2(in[0], in[1], 2); }, {x, w}));
  EXPECT_TRUE(test::gradients_are_correct([](const Inputs& in) { return polyphase_weights(in[0], 2); }, {w}));
  const TensorD g = random_uniform({4, 3, 3}, rng);
  EXPECT_TRUE(
      test::gradients_are_correct([](const Inputs& in) { return polyphase_weights_adjoint(in[0], 5, 2); }, {g}));
}

TEST(PolyphaseConv1dTest, BadInputIsRefused) {
  const TensorD x = TensorD::zeros({1, 2, 4});
  EXPECT_THROW(conv1d_upsampled2(x, TensorD::zeros({3, 2, 4}), 1), std::invalid_argument);
  EXPECT_THROW(conv1d_upsampled2(x, TensorD::zeros({3, 5, 5}), 2), std::invalid_argument);
  EXPECT_THROW(conv1d_upsampled2(TensorD::zeros({2, 4}), TensorD::zeros({3, 2, 5}), 2), std::invalid_argument);
  EXPECT_THROW(polyphase_weights(TensorD::zeros({3, 2}), 2), std::invalid_argument);
  EXPECT_THROW(polyphase_weights(TensorD::zeros({3, 2, 5}), -1), std::invalid_argument);
  EXPECT_THROW(polyphase_weights_adjoint(TensorD::zeros({3, 2, 3}), 5, 2), std::invalid_argument);
  EXPECT_THROW(polyphase_weights_adjoint(TensorD::zeros({4, 2, 2}), 5, 2), std::invalid_argument);
}

}  // namespace
}  // namespace motion
