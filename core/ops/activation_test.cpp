// Activations: values and first/second-order finite-difference checks
// (inputs kept away from relu's kink at 0).
#include "core/ops/activation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tests/support/gradcheck.h"

namespace motion {
namespace {

using test::gradients_are_correct;
using test::random_away_from_zero;
using test::to_vector;
using ::testing::DoubleNear;
using ::testing::ElementsAre;
using Inputs = std::vector<TensorD>;

TEST(ActivationTest, Values) {
  const TensorD x = TensorD::from_vector({4}, {-2, -0.5, 0.5, 2});
  EXPECT_THAT(to_vector(relu(x)), ElementsAre(0, 0, 0.5, 2));
  EXPECT_THAT(to_vector(leaky_relu(x, 0.2)), ElementsAre(DoubleNear(-0.4, 1e-15), DoubleNear(-0.1, 1e-15), 0.5, 2));
  EXPECT_NEAR(to_vector(tanh(x))[3], std::tanh(2.0), 1e-15);
  EXPECT_NEAR(to_vector(sigmoid(x))[0], 1.0 / (1.0 + std::exp(2.0)), 1e-15);
}

TEST(ActivationTest, SigmoidIsStableForLargeInputs) {
  const TensorD x = TensorD::from_vector({2}, {-800, 800});
  const std::vector<double> y = to_vector(sigmoid(x));
  EXPECT_EQ(y[0], 0.0);
  EXPECT_EQ(y[1], 1.0);
}

TEST(ActivationGradcheck, Relu) {
  std::mt19937_64 rng(11);
  EXPECT_TRUE(
      gradients_are_correct([](const Inputs& in) { return relu(in[0]); }, {random_away_from_zero({3, 4, 5}, rng)}));
}

TEST(ActivationGradcheck, LeakyRelu) {
  std::mt19937_64 rng(12);
  EXPECT_TRUE(gradients_are_correct([](const Inputs& in) { return leaky_relu(in[0], 0.2); },
                                    {random_away_from_zero({2, 3, 7}, rng)}));
}

TEST(ActivationGradcheck, Tanh) {
  std::mt19937_64 rng(13);
  EXPECT_TRUE(gradients_are_correct([](const Inputs& in) { return tanh(in[0]); },
                                    {random_away_from_zero({4, 6}, rng, 0.0, 2.0)}));
}

TEST(ActivationGradcheck, Sigmoid) {
  std::mt19937_64 rng(14);
  EXPECT_TRUE(gradients_are_correct([](const Inputs& in) { return sigmoid(in[0]); },
                                    {random_away_from_zero({4, 6}, rng, 0.0, 3.0)}));
}

}  // namespace
}  // namespace motion
