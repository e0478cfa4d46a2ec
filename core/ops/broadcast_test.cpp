// broadcast_shapes / broadcast_to / sum_to_shape: NumPy rules and
// first/second-order finite-difference checks.
#include "core/ops/broadcast.h"

#include <gtest/gtest.h>

#include <random>

#include "core/ops/elementwise.h"
#include "core/ops/shape_ops.h"
#include "core/parallel/thread_pool.h"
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

// A bias {1, C, 1} over (B, C, T) takes its own loops (by rows, the channels'
// sums in a register, split over the threads); they give the values of the
// general broadcast ({C, 1} takes it), at one and two threads.
TEST(BroadcastTest, ChannelBiasLoopsGiveTheGeneralLoopsValues) {
  const int threads = num_threads();
  for (const int t : {1, 2}) {
    set_num_threads(t);
    for (const Shape& shape : {Shape{3, 4, 5}, Shape{64, 96, 16}}) {
      std::mt19937_64 rng(static_cast<uint64_t>(shape[0]));
      const TensorD x = random_uniform(shape, rng);
      const TensorD bias = random_uniform({1, shape[1], 1}, rng);
      const TensorD general = add(x, reshape(bias, {shape[1], 1}));
      const TensorD fast = add(x, bias);
      EXPECT_EQ(fast.to_vector(), general.to_vector());
      const TensorD sums = sum_to_shape(x, {1, shape[1], 1});
      EXPECT_EQ(sums.to_vector(), sum_to_shape(x, {shape[1], 1}).to_vector());
    }
  }
  set_num_threads(threads);
}

}  // namespace
}  // namespace motion
