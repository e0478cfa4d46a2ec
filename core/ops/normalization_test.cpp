// l2_norm_per_sample and batch_norm1d: values, running statistics, and
// first/second-order finite-difference checks (train and eval modes).
#include "core/ops/normalization.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tests/support/gradcheck.h"

namespace motion {
namespace {

using test::gradients_are_correct;
using test::random_uniform;
using test::to_vector;
using Inputs = std::vector<TensorD>;

BatchNormState<double> fresh_state(int64_t channels) {
  BatchNormState<double> s;
  s.running_mean = TensorD::zeros({channels});
  s.running_var = TensorD::ones({channels});
  return s;
}

TEST(NormalizationTest, L2NormPerSample) {
  const TensorD x = TensorD::from_vector({2, 2}, {3, 4, 0, 0});
  EXPECT_EQ(to_vector(l2_norm_per_sample(x)), (std::vector<double>{5, 0}));
}

TEST(NormalizationTest, BatchNormTrainingNormalisesAndUpdatesRunningStatistics) {
  const TensorD x = TensorD::from_vector({2, 1, 2}, {1, 2, 3, 4});  // mean 2.5, biased var 1.25
  BatchNormState<double> s = fresh_state(1);
  const std::vector<double> y = to_vector(batch_norm1d(x, TensorD(), TensorD(), s, true));
  EXPECT_NEAR(y[0], -1.5 / std::sqrt(1.25 + 1e-5), 1e-12);
  EXPECT_NEAR(s.running_mean.item(), 0.25, 1e-15);                    // 0.9 * 0 + 0.1 * 2.5
  EXPECT_NEAR(s.running_var.item(), 0.9 + 0.1 * (5.0 / 3.0), 1e-15);  // unbiased var 5/3
}

TEST(NormalizationTest, BatchNormEvalUsesRunningStatistics) {
  const TensorD x = TensorD::from_vector({1, 1, 2}, {1, 3});
  BatchNormState<double> s = fresh_state(1);
  s.running_mean.data()[0] = 1;
  s.running_var.data()[0] = 4;
  const std::vector<double> y = to_vector(batch_norm1d(x, TensorD(), TensorD(), s, false));
  EXPECT_NEAR(y[1], 2.0 / std::sqrt(4 + 1e-5), 1e-12);
}

TEST(NormalizationGradcheck, L2NormPerSample) {
  std::mt19937_64 rng(81);
  EXPECT_TRUE(gradients_are_correct([](const Inputs& in) { return l2_norm_per_sample(in[0]); },
                                    {random_uniform({3, 2, 4}, rng)}));
}

TEST(NormalizationGradcheck, BatchNormTraining) {
  std::mt19937_64 rng(82);
  const TensorD x = random_uniform({4, 3, 5}, rng);
  const TensorD gamma = random_uniform({3}, rng, 0.5, 1.5);
  const TensorD beta = random_uniform({3}, rng);
  EXPECT_TRUE(gradients_are_correct(
      [](const Inputs& in) {
        BatchNormState<double> s = fresh_state(3);
        return batch_norm1d(in[0], in[1], in[2], s, true);
      },
      {x, gamma, beta}, {.eps = 1e-6, .atol = 1e-6, .rtol = 1e-5}));
}

TEST(NormalizationGradcheck, BatchNormTwoDimensionalInput) {
  std::mt19937_64 rng(83);
  const TensorD x = random_uniform({6, 4}, rng);
  EXPECT_TRUE(gradients_are_correct(
      [](const Inputs& in) {
        BatchNormState<double> s = fresh_state(4);
        return batch_norm1d(in[0], TensorD(), TensorD(), s, true);
      },
      {x}, {.eps = 1e-6, .atol = 1e-6, .rtol = 1e-5}));
}

TEST(NormalizationGradcheck, BatchNormEval) {
  std::mt19937_64 rng(84);
  const TensorD x = random_uniform({2, 3, 4}, rng);
  const TensorD gamma = random_uniform({3}, rng, 0.5, 1.5);
  const TensorD beta = random_uniform({3}, rng);
  EXPECT_TRUE(gradients_are_correct(
      [](const Inputs& in) {
        BatchNormState<double> s = fresh_state(3);
        return batch_norm1d(in[0], in[1], in[2], s, false);
      },
      {x, gamma, beta}));
}

}  // namespace
}  // namespace motion
