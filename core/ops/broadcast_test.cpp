// broadcast_shapes / broadcast_to / sum_to_shape: NumPy rules and
// first/second-order finite-difference checks.
#include "core/ops/broadcast.h"

#include <gtest/gtest.h>

#include <random>

#include "tests/support/gradcheck.h"

namespace motion {
namespace {

using test::gradients_are_correct;
using test::random_uniform;
using Inputs = std::vector<TensorD>;

TEST(BroadcastTest, Shapes) {
  EXPECT_EQ(broadcast_shapes({2, 1, 4}, {3, 1}), (Shape{2, 3, 4}));
  EXPECT_EQ(broadcast_shapes({}, {5}), (Shape{5}));
  EXPECT_THROW(broadcast_shapes({2, 3}, {4}), std::invalid_argument);
}

TEST(BroadcastGradcheck, BroadcastToAndSumToShape) {
  std::mt19937_64 rng(101);
  EXPECT_TRUE(gradients_are_correct(
      [](const Inputs& in) {
        return broadcast_to(in[0], {2, 3, 4});
      },
      {random_uniform({3, 1}, rng)}));
  EXPECT_TRUE(gradients_are_correct(
      [](const Inputs& in) {
        return sum_to_shape(in[0], {1, 3, 1});
      },
      {random_uniform({2, 3, 4}, rng)}));
}

}  // namespace
}  // namespace motion
