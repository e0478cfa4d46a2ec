// Elementwise ops: values, broadcasting and first- and second-order
// finite-difference checks (float64).
#include "core/ops/elementwise.h"

#include <gtest/gtest.h>

#include <random>

#include "core/ops/reduction.h"
#include "tests/support/gradcheck.h"

namespace motion {
namespace {

using test::gradients_are_correct;
using test::random_away_from_zero;
using test::random_uniform;
using Inputs = std::vector<TensorD>;

TEST(ElementwiseTest, AddBroadcastsABiasOverBatchAndTime) {
  const TensorD x = TensorD::from_vector({2, 3, 1}, {1, 2, 3, 4, 5, 6});
  const TensorD b = TensorD::from_vector({1, 3, 1}, {10, 20, 30});
  const TensorD y = add(x, b);
  EXPECT_EQ(y.shape(), (Shape{2, 3, 1}));
  EXPECT_EQ(y.data()[0], 11);
  EXPECT_EQ(y.data()[5], 36);
}

TEST(ElementwiseTest, RejectsIncompatibleShapes) {
  const TensorD a = TensorD::zeros({2, 3});
  const TensorD b = TensorD::zeros({4});
  EXPECT_THROW(add(a, b), std::invalid_argument);
}

TEST(ElementwiseTest, DivAndSqrtValues) {
  const TensorD a = TensorD::from_vector({2}, {1, 9});
  const TensorD b = TensorD::from_vector({2}, {4, 3});
  EXPECT_DOUBLE_EQ(div(a, b).data()[0], 0.25);
  EXPECT_DOUBLE_EQ(sqrt(a).data()[1], 3.0);
}

TEST(ElementwiseGradcheck, AddSubMulDivWithBroadcast) {
  std::mt19937_64 rng(1);
  const TensorD a = random_uniform({2, 3, 4}, rng);
  const TensorD b = random_uniform({1, 3, 1}, rng);
  const TensorD c = random_away_from_zero({3, 4}, rng, 0.5, 1.5);
  EXPECT_TRUE(gradients_are_correct([](const Inputs& in) { return add(in[0], in[1]); }, {a, b}));
  EXPECT_TRUE(gradients_are_correct([](const Inputs& in) { return sub(in[0], in[1]); }, {a, b}));
  EXPECT_TRUE(gradients_are_correct([](const Inputs& in) { return mul(in[0], in[1]); }, {a, b}));
  EXPECT_TRUE(gradients_are_correct([](const Inputs& in) { return div(in[0], in[1]); }, {a, c}));
}

TEST(ElementwiseGradcheck, ScalarOps) {
  std::mt19937_64 rng(2);
  const TensorD x = random_uniform({3, 5}, rng);
  EXPECT_TRUE(gradients_are_correct([](const Inputs& in) { return add_scalar(in[0], 0.7); }, {x}));
  EXPECT_TRUE(gradients_are_correct([](const Inputs& in) { return mul_scalar(in[0], -1.3); }, {x}));
  EXPECT_TRUE(gradients_are_correct([](const Inputs& in) { return neg(in[0]); }, {x}));
}

TEST(ElementwiseGradcheck, SquareSqrtExpLog) {
  std::mt19937_64 rng(3);
  const TensorD x = random_uniform({4, 3}, rng);
  const TensorD positive = random_uniform({4, 3}, rng, 0.5, 2.0);
  EXPECT_TRUE(gradients_are_correct([](const Inputs& in) { return square(in[0]); }, {x}));
  EXPECT_TRUE(gradients_are_correct([](const Inputs& in) { return sqrt(in[0]); }, {positive}));
  EXPECT_TRUE(gradients_are_correct([](const Inputs& in) { return exp(in[0]); }, {x}));
  EXPECT_TRUE(gradients_are_correct([](const Inputs& in) { return log(in[0]); }, {positive}));
}

TEST(ElementwiseGradcheck, MulConstantIsLinearInItsInput) {
  std::mt19937_64 rng(4);
  const TensorD x = random_uniform({2, 5}, rng);
  const TensorD mask = random_uniform({2, 5}, rng);
  EXPECT_TRUE(gradients_are_correct([mask](const Inputs& in) { return mul_constant(in[0], mask); }, {x}));
}

TEST(ElementwiseGradcheck, ComposedExpressionSharesInputs) {
  std::mt19937_64 rng(5);
  const TensorD x = random_uniform({3, 3}, rng, 0.2, 1.0);
  EXPECT_TRUE(gradients_are_correct(
      [](const Inputs& in) { return div(mul(in[0], exp(in[0])), add_scalar(square(in[0]), 1.0)); }, {x}));
}

}  // namespace
}  // namespace motion
