// matmul (with transpose flags) and linear: values and first/second-order
// finite-difference checks.
#include "core/ops/matmul.h"

#include <gtest/gtest.h>

#include <random>

#include "tests/support/gradcheck.h"

namespace motion {
namespace {

using test::gradients_are_correct;
using test::random_uniform;
using test::to_vector;
using Inputs = std::vector<TensorD>;

TEST(MatmulTest, Values) {
  const TensorD a = TensorD::from_vector({2, 2}, {1, 2, 3, 4});
  const TensorD b = TensorD::from_vector({2, 2}, {5, 6, 7, 8});
  EXPECT_EQ(to_vector(matmul(a, b)), (std::vector<double>{19, 22, 43, 50}));
  EXPECT_EQ(to_vector(matmul(a, b, true, false)), (std::vector<double>{26, 30, 38, 44}));
  EXPECT_EQ(to_vector(matmul(a, b, false, true)), (std::vector<double>{17, 23, 39, 53}));
}

TEST(MatmulTest, RejectsMismatchedInnerDimensions) {
  EXPECT_THROW(matmul(TensorD::zeros({2, 3}), TensorD::zeros({2, 3})), std::invalid_argument);
}

TEST(MatmulGradcheck, AllTransposeCombinations) {
  std::mt19937_64 rng(61);
  const TensorD a = random_uniform({3, 4}, rng);
  const TensorD b = random_uniform({4, 2}, rng);
  const TensorD at = random_uniform({4, 3}, rng);
  const TensorD bt = random_uniform({2, 4}, rng);
  EXPECT_TRUE(gradients_are_correct([](const Inputs& in) { return matmul(in[0], in[1]); }, {a, b}));
  EXPECT_TRUE(gradients_are_correct([](const Inputs& in) { return matmul(in[0], in[1], true, false); }, {at, b}));
  EXPECT_TRUE(gradients_are_correct([](const Inputs& in) { return matmul(in[0], in[1], false, true); }, {a, bt}));
  EXPECT_TRUE(gradients_are_correct([](const Inputs& in) { return matmul(in[0], in[1], true, true); }, {at, bt}));
}

TEST(MatmulGradcheck, Linear) {
  std::mt19937_64 rng(62);
  const TensorD x = random_uniform({5, 4}, rng);
  const TensorD w = random_uniform({3, 4}, rng);
  const TensorD b = random_uniform({3}, rng);
  EXPECT_TRUE(gradients_are_correct([](const Inputs& in) { return linear(in[0], in[1], in[2]); }, {x, w, b}));
}

}  // namespace
}  // namespace motion
