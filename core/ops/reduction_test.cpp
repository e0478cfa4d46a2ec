// Reductions: values and first/second-order finite-difference checks.
#include "core/ops/reduction.h"

#include <gtest/gtest.h>

#include <random>

#include "tests/support/gradcheck.h"

namespace motion {
namespace {

using test::gradients_are_correct;
using test::random_uniform;
using test::to_vector;
using Inputs = std::vector<TensorD>;

TEST(ReductionTest, Values) {
  const TensorD x = TensorD::from_vector({2, 3}, {1, 2, 3, 4, 5, 6});
  EXPECT_EQ(sum(x).item(), 21);
  EXPECT_EQ(mean(x).item(), 3.5);
  EXPECT_EQ(to_vector(sum_dims(x, {0}, false)), (std::vector<double>{5, 7, 9}));
  EXPECT_EQ(to_vector(mean_dims(x, {1}, true)), (std::vector<double>{2, 5}));
  EXPECT_EQ(mean_dims(x, {1}, true).shape(), (Shape{2, 1}));
}

TEST(ReductionTest, RejectsBadDims) {
  const TensorD x = TensorD::zeros({2, 3});
  EXPECT_THROW(sum_dims(x, {2}, false), std::out_of_range);
}

TEST(ReductionGradcheck, SumAndMean) {
  std::mt19937_64 rng(41);
  const TensorD x = random_uniform({3, 4, 2}, rng);
  EXPECT_TRUE(gradients_are_correct([](const Inputs& in) { return sum(in[0]); }, {x}));
  EXPECT_TRUE(gradients_are_correct([](const Inputs& in) { return mean(in[0]); }, {x}));
}

TEST(ReductionGradcheck, SumAndMeanOverDims) {
  std::mt19937_64 rng(42);
  const TensorD x = random_uniform({3, 4, 2}, rng);
  EXPECT_TRUE(gradients_are_correct([](const Inputs& in) { return sum_dims(in[0], {0, 2}, false); }, {x}));
  EXPECT_TRUE(gradients_are_correct([](const Inputs& in) { return mean_dims(in[0], {1}, true); }, {x}));
}

}  // namespace
}  // namespace motion
