// backward_sum_concurrently against backward() of the summed loss, at one and
// two threads, on losses that share leaves (and, once, an interior node).
#include "core/autograd/concurrent_backward.h"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "core/autograd/engine.h"
#include "core/ops/ops.h"
#include "core/parallel/thread_pool.h"
#include "tests/support/gradcheck.h"

namespace motion {
namespace {

struct Leaves {
  TensorD w, v;
};

Leaves fresh_leaves() {
  std::mt19937_64 rng(12);
  Leaves l{test::random_uniform({3, 4}, rng), test::random_uniform({4}, rng)};
  l.w.set_requires_grad(true);
  l.v.set_requires_grad(true);
  return l;
}

// Three losses over the same leaves; the last two share h.
std::vector<TensorD> losses_of(const Leaves& l) {
  const TensorD h = tanh(matmul(l.w, reshape(l.v, {4, 1})));
  return {sum(square(l.w)), mean(mul(h, h)), sum(exp(h))};
}

TEST(ConcurrentBackwardTest, MatchesBackwardOfTheSumAtOneAndTwoThreads) {
  const int threads = num_threads();
  const Leaves expected = fresh_leaves();
  const std::vector<TensorD> e = losses_of(expected);
  backward(add(add(e[0], e[1]), e[2]));
  for (const int t : {1, 2}) {
    set_num_threads(t);
    const Leaves got = fresh_leaves();
    backward_sum_concurrently(losses_of(got), {got.w, got.v});
    backward_sum_concurrently(losses_of(got), {got.w, got.v});  // accumulates like backward
    for (int64_t i = 0; i < 12; ++i) EXPECT_NEAR(got.w.grad().data()[i], 2 * expected.w.grad().data()[i], 1e-12);
    for (int64_t i = 0; i < 4; ++i) EXPECT_NEAR(got.v.grad().data()[i], 2 * expected.v.grad().data()[i], 1e-12);
    EXPECT_FALSE(got.w.grad().requires_grad());
  }
  set_num_threads(threads);
}

TEST(ConcurrentBackwardTest, RejectsTargetsThatAreNotLeaves) {
  const Leaves l = fresh_leaves();
  EXPECT_THROW(backward_sum_concurrently(losses_of(l), {mul_scalar(l.w, 2.0)}), std::invalid_argument);
}

}  // namespace
}  // namespace motion
