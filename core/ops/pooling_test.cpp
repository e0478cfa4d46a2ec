// max_pool1d and upsample_nearest1d: values, PyTorch's tie rule, and
// first/second-order finite-difference checks (pooling inputs are distinct so
// the arg-max does not flip under the finite-difference step).
#include "core/ops/pooling.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include "core/autograd/engine.h"
#include "core/ops/reduction.h"
#include "tests/support/gradcheck.h"

namespace motion {
namespace {

using test::gradients_are_correct;
using test::to_vector;
using Inputs = std::vector<TensorD>;

// Distinct values 0.1 apart, shuffled.
TensorD distinct_values(const Shape& shape, uint64_t seed) {
  TensorD t = TensorD::empty(shape);
  std::vector<double> v(static_cast<std::size_t>(t.numel()));
  std::iota(v.begin(), v.end(), 0.0);
  std::mt19937_64 rng(seed);
  std::shuffle(v.begin(), v.end(), rng);
  for (std::size_t i = 0; i < v.size(); ++i) t.data()[i] = 0.1 * v[i] - 1.0;
  return t;
}

TEST(PoolingTest, MaxPoolValuesAndTies) {
  const TensorD x = TensorD::from_vector({1, 1, 6}, {1, 3, 2, 2, 5, 4});
  EXPECT_EQ(to_vector(max_pool1d(x, 2, 2)), (std::vector<double>{3, 2, 5}));
  // A tie sends the gradient to the first maximum.
  TensorD leaf = TensorD::from_vector({1, 1, 2}, {7, 7});
  leaf.set_requires_grad(true);
  const TensorD grads = grad<double>({sum(max_pool1d(leaf, 2, 2))}, {leaf})[0];
  EXPECT_EQ(to_vector(grads), (std::vector<double>{1, 0}));
}

TEST(PoolingTest, UpsampleRepeatsEachStep) {
  const TensorD x = TensorD::from_vector({1, 2, 2}, {1, 2, 3, 4});
  EXPECT_EQ(to_vector(upsample_nearest1d(x, 2)), (std::vector<double>{1, 1, 2, 2, 3, 3, 4, 4}));
}

// Inference (no input needs a gradient) takes a direct path without an index.
TEST(PoolingTest, InferencePathMatchesTheRecordedPath) {
  const TensorD x = distinct_values({2, 3, 9}, 34);
  TensorD leaf = x.clone();
  leaf.set_requires_grad(true);
  EXPECT_EQ(to_vector(max_pool1d(x, 3, 2)), to_vector(max_pool1d(leaf, 3, 2)));
  EXPECT_EQ(to_vector(upsample_nearest1d(x, 3)), to_vector(upsample_nearest1d(leaf, 3)));
  EXPECT_FALSE(max_pool1d(x, 2, 2).requires_grad());
  EXPECT_TRUE(upsample_nearest1d(leaf, 2).requires_grad());
  // NaN wins a window on both paths, wherever it sits in the window.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const TensorD with_nan = TensorD::from_vector({1, 1, 8}, {1, nan, nan, 2, 2, 3, nan, nan});
  TensorD nan_leaf = with_nan.clone();
  nan_leaf.set_requires_grad(true);
  for (const TensorD& pooled : {max_pool1d(with_nan, 2, 2), max_pool1d(nan_leaf, 2, 2)}) {
    const std::vector<double> v = to_vector(pooled);
    ASSERT_EQ(v.size(), 4u);
    EXPECT_TRUE(std::isnan(v[0]) && std::isnan(v[1]) && std::isnan(v[3]));
    EXPECT_EQ(v[2], 3);
  }
}

TEST(PoolingGradcheck, MaxPool) {
  EXPECT_TRUE(gradients_are_correct([](const Inputs& in) { return max_pool1d(in[0], 2, 2); },
                                    {distinct_values({2, 3, 8}, 31)}));
  EXPECT_TRUE(gradients_are_correct([](const Inputs& in) { return max_pool1d(in[0], 3, 2); },
                                    {distinct_values({2, 2, 9}, 32)}));
}

TEST(PoolingGradcheck, UpsampleNearest) {
  std::mt19937_64 rng(33);
  EXPECT_TRUE(gradients_are_correct([](const Inputs& in) { return upsample_nearest1d(in[0], 2); },
                                    {test::random_uniform({2, 3, 4}, rng)}));
}

}  // namespace
}  // namespace motion
