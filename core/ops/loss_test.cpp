// softmax, cross_entropy and bce_with_logits: values and first/second-order
// finite-difference checks.
#include "core/ops/loss.h"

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

TEST(LossTest, SoftmaxRowsSumToOneAndAreShiftInvariant) {
  const TensorD x = TensorD::from_vector({2, 3}, {1, 2, 3, 1001, 1002, 1003});
  const std::vector<double> s = to_vector(softmax(x));
  EXPECT_NEAR(s[0] + s[1] + s[2], 1.0, 1e-15);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(s[i], s[i + 3], 1e-15);
}

TEST(LossTest, CrossEntropyValue) {
  const TensorD z = TensorD::from_vector({1, 2}, {0, 0});
  EXPECT_NEAR(cross_entropy(z, {1}).item(), std::log(2.0), 1e-15);
  EXPECT_THROW(cross_entropy(z, {2}), std::out_of_range);
  EXPECT_THROW(cross_entropy(z, {0, 1}), std::invalid_argument);
}

TEST(LossTest, PredictedClassesAreEachRowsLargestLogitFirstOnTies) {
  const TensorF z = TensorF::from_vector({3, 3}, {0.1f, 2.f, -1.f, 5.f, 5.f, 0.f, -3.f, -2.f, -1.f});
  EXPECT_EQ(predicted_classes(z), (std::vector<int64_t>{1, 0, 2}));
  EXPECT_THROW(predicted_classes(TensorF::zeros({3})), std::invalid_argument);
  EXPECT_THROW(predicted_classes(TensorF::zeros({2, 0})), std::invalid_argument);
}

TEST(LossTest, BceWithLogitsIsStable) {
  const TensorD z = TensorD::from_vector({2}, {-1000, 1000});
  const TensorD y = TensorD::from_vector({2}, {0, 1});
  EXPECT_NEAR(bce_with_logits(z, y).item(), 0.0, 1e-12);
}

TEST(LossGradcheck, Softmax) {
  std::mt19937_64 rng(71);
  EXPECT_TRUE(gradients_are_correct([](const Inputs& in) { return softmax(in[0]); }, {random_uniform({3, 4}, rng)}));
}

TEST(LossGradcheck, CrossEntropy) {
  std::mt19937_64 rng(72);
  EXPECT_TRUE(gradients_are_correct(
      [](const Inputs& in) {
        return cross_entropy(in[0], {2, 0, 3, 2});
      },
      {random_uniform({4, 5}, rng, -2, 2)}));
}

TEST(LossGradcheck, BceWithLogitsInLogitsAndTargets) {
  std::mt19937_64 rng(73);
  const TensorD z = random_uniform({6}, rng, -3, 3);
  const TensorD y = random_uniform({6}, rng, 0, 1);
  EXPECT_TRUE(gradients_are_correct([](const Inputs& in) { return bce_with_logits(in[0], in[1]); }, {z, y}));
}

}  // namespace
}  // namespace motion
