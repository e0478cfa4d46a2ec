#include "core/autograd/engine.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "core/ops/ops.h"
#include "core/parallel/thread_pool.h"
#include "tests/support/gradcheck.h"

namespace motion {
namespace {

TensorD leaf(const Shape& shape, std::vector<double> values) {
  TensorD t = TensorD::from_vector(shape, std::move(values));
  t.set_requires_grad(true);
  return t;
}

void expect_values(const TensorD& t, const std::vector<double>& expected, double tolerance = 1e-12) {
  ASSERT_EQ(t.numel(), static_cast<int64_t>(expected.size()));
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_NEAR(t.data()[i], expected[i], tolerance) << "element " << i;
}

TEST(EngineTest, AccumulatesWhenATensorIsUsedTwice) {
  const TensorD x = leaf({3}, {1.0, 2.0, 3.0});
  // y = sum(x * x + x): dy/dx = 2x + 1
  const TensorD y = sum(add(mul(x, x), x));
  const auto g = grad<double>({y}, {x});
  expect_values(g[0], {3.0, 5.0, 7.0});
}

TEST(EngineTest, AccumulatesOverDiamondShapedGraphs) {
  const TensorD x = leaf({2}, {0.5, -1.5});
  const TensorD a = mul_scalar(x, 2.0);
  const TensorD b = square(a);  // b = 4 x^2
  const TensorD c = exp(a);     // c = e^{2x}
  const TensorD y = sum(mul(b, c));
  const auto g = grad<double>({y}, {x});
  for (int i = 0; i < 2; ++i) {
    const double v = x.data()[i];
    // d/dx 4x^2 e^{2x} = (8x + 8x^2) e^{2x}
    EXPECT_NEAR(g[0].data()[i], (8 * v + 8 * v * v) * std::exp(2 * v), 1e-12);
  }
}

TEST(EngineTest, BackwardAccumulatesIntoLeafGrads) {
  TensorD x = leaf({2}, {1.0, -2.0});
  TensorD w = leaf({2}, {3.0, 4.0});
  const TensorD constant = TensorD::from_vector({2}, {1.0, 1.0});
  backward(sum(mul(mul(x, w), constant)));
  expect_values(x.grad(), {3.0, 4.0});
  expect_values(w.grad(), {1.0, -2.0});
  EXPECT_FALSE(constant.grad().defined());
  EXPECT_FALSE(x.grad().requires_grad());
  // A second backward adds to the existing gradients.
  backward(sum(mul(x, w)));
  expect_values(x.grad(), {6.0, 8.0});
  expect_values(w.grad(), {2.0, -4.0});
  x.zero_grad();
  EXPECT_FALSE(x.grad().defined());
}

TEST(EngineTest, BackwardIntoChosenLeavesLeavesTheOthersAlone) {
  const TensorD w = leaf({2}, {0.5, -2.0});
  const TensorD v = leaf({2}, {3.0, 4.0});
  const TensorD loss = sum(mul(mul(w, w), v));  // d/dw = 2 w v, d/dv = w^2
  backward_into(loss, {w});
  expect_values(w.grad(), {3.0, -16.0});
  EXPECT_FALSE(v.grad().defined());
  backward_into(loss, {w, v});  // accumulates, like backward
  expect_values(w.grad(), {6.0, -32.0});
  expect_values(v.grad(), {0.25, 4.0});
  EXPECT_THROW(backward_into(loss, {mul_scalar(w, 2.0)}), std::invalid_argument);
}

TEST(EngineTest, BackwardGradIsNotAliasedWithTheGradOutput) {
  TensorD x = leaf({2}, {1.0, 2.0});
  const TensorD grad_output = TensorD::from_vector({2}, {5.0, 6.0});
  backward(add_scalar(x, 1.0), grad_output);
  expect_values(x.grad(), {5.0, 6.0});
  grad_output.detach().data()[0] = 100.0;
  expect_values(x.grad(), {5.0, 6.0});
}

TEST(EngineTest, GradWithRespectToNonLeafInputs) {
  const TensorD x = leaf({2}, {1.0, 2.0});
  const TensorD h = square(x);  // non-leaf
  const TensorD y = sum(mul_scalar(h, 3.0));
  const auto g = grad<double>({y}, {h, x});
  expect_values(g[0], {3.0, 3.0});
  expect_values(g[1], {6.0, 12.0});
}

TEST(EngineTest, UnusedInputsGetZeros) {
  const TensorD x = leaf({2}, {1.0, 2.0});
  const TensorD unused = leaf({3, 2}, {1, 2, 3, 4, 5, 6});
  const TensorD no_grad = TensorD::ones({4});
  const auto g = grad<double>({sum(x)}, {x, unused, no_grad});
  expect_values(g[0], {1.0, 1.0});
  EXPECT_EQ(g[1].shape(), (Shape{3, 2}));
  expect_values(g[1], std::vector<double>(6, 0.0));
  EXPECT_EQ(g[2].shape(), (Shape{4}));
  expect_values(g[2], std::vector<double>(4, 0.0));
}

TEST(EngineTest, GradDoesNotTouchLeafGrads) {
  TensorD x = leaf({2}, {1.0, 2.0});
  grad<double>({sum(square(x))}, {x});
  EXPECT_FALSE(x.grad().defined());
}

TEST(EngineTest, ResultsWithoutCreateGraphHaveNoGraph) {
  const TensorD x = leaf({3}, {0.1, 0.2, 0.3});
  const auto g = grad<double>({sum(mul(tanh(x), x))}, {x}, {}, false);
  EXPECT_FALSE(g[0].requires_grad());
  EXPECT_TRUE(g[0].is_leaf());
  const auto g2 = grad<double>({sum(mul(tanh(x), x))}, {x}, {}, true);
  EXPECT_TRUE(g2[0].requires_grad());
  EXPECT_FALSE(g2[0].is_leaf());
  EXPECT_LT(test::max_abs_difference(g[0], g2[0]), 1e-15);
  EXPECT_TRUE(GradMode::enabled());  // grad() restores the grad mode
}

TEST(EngineTest, SecondDerivativeOfCubeIsAnalytic) {
  const TensorD x = leaf({3}, {-1.5, 0.5, 2.0});
  const TensorD y = sum(mul(square(x), x));  // sum x^3
  const auto first = grad<double>({y}, {x}, {}, true);
  expect_values(first[0], {3 * 2.25, 3 * 0.25, 3 * 4.0});
  const auto second = grad<double>({sum(first[0])}, {x}, {}, true);
  expect_values(second[0], {-9.0, 3.0, 12.0});
  const auto third = grad<double>({sum(second[0])}, {x});
  expect_values(third[0], {6.0, 6.0, 6.0});
}

// Branches of at least kMinElementsPerChunk elements run concurrently at two
// threads: the gradients, first and second order, are the same values as at
// one thread (each tensor's gradient is summed in its consumers' order).
TEST(EngineTest, ConcurrentBranchesGiveTheValuesOfOneThread) {
  const int threads = num_threads();
  const int64_t n = kMinElementsPerChunk + 7;
  std::vector<double> values(static_cast<std::size_t>(n));
  for (int64_t i = 0; i < n; ++i) values[static_cast<std::size_t>(i)] = std::sin(0.001 * static_cast<double>(i));
  std::vector<std::vector<double>> first_order, second_order;
  for (const int t : {1, 2}) {
    set_num_threads(t);
    const TensorD x = leaf({n}, values);
    // Two large branches from x: y = sum(x^3) + sum(exp(x) * x).
    const TensorD y = add(sum(mul(square(x), x)), sum(mul(exp(x), x)));
    const TensorD g = grad<double>({y}, {x}, {}, true)[0];  // 3x^2 + (x + 1) e^x
    const TensorD h = grad<double>({sum(g)}, {x})[0];       // 6x + (x + 2) e^x
    first_order.push_back(g.to_vector());
    second_order.push_back(h.to_vector());
    for (int64_t i = 0; i < n; i += 997) {
      const double v = values[static_cast<std::size_t>(i)];
      EXPECT_NEAR(g.data()[i], 3 * v * v + (v + 1) * std::exp(v), 1e-12);
      EXPECT_NEAR(h.data()[i], 6 * v + (v + 2) * std::exp(v), 1e-12);
    }
  }
  set_num_threads(threads);
  EXPECT_EQ(first_order[0], first_order[1]);
  EXPECT_EQ(second_order[0], second_order[1]);
}

TEST(EngineTest, SeveralOutputsWithGradOutputs) {
  const TensorD x = leaf({2}, {1.0, 2.0});
  const TensorD a = mul_scalar(x, 2.0);
  const TensorD b = square(x);
  const auto g = grad<double>({a, b}, {x}, {TensorD::from_vector({2}, {1.0, 10.0}), TensorD::ones({2})});
  expect_values(g[0], {2.0 + 2.0, 20.0 + 4.0});
  // The same output twice counts twice.
  const auto twice = grad<double>({sum(x), sum(x)}, {x});
  expect_values(twice[0], {2.0, 2.0});
}

TEST(EngineTest, GradOfAnInputWithRespectToItselfIsTheGradOutput) {
  const TensorD x = leaf({2}, {1.0, 2.0});
  const auto g = grad<double>({x}, {x}, {TensorD::from_vector({2}, {3.0, 4.0})});
  expect_values(g[0], {3.0, 4.0});
}

TEST(EngineTest, RejectsBadGradOutputs) {
  const TensorD x = leaf({2, 3}, {1, 2, 3, 4, 5, 6});
  const TensorD y = mul_scalar(x, 2.0);
  EXPECT_THROW(grad<double>({y}, {x}, {TensorD::ones({3, 2})}), std::invalid_argument);
  EXPECT_THROW(grad<double>({y}, {x}, {TensorD::ones({6})}), std::invalid_argument);
  EXPECT_THROW(grad<double>({y}, {x}), std::invalid_argument);  // non-scalar output without grad_output
  EXPECT_THROW(backward(y), std::invalid_argument);
  EXPECT_THROW(backward(y, TensorD::ones({2})), std::invalid_argument);
  EXPECT_THROW(grad<double>({y}, {x}, {TensorD::ones({2, 3}), TensorD::ones({2, 3})}), std::invalid_argument);
  // A one-element output of any rank defaults to 1.
  const auto g = grad<double>({sum_dims(reshape(y, {1, 6}), {1}, true)}, {x});
  expect_values(g[0], std::vector<double>(6, 2.0));
}

TEST(EngineTest, NoGradGuardStopsRecording) {
  const TensorD x = leaf({2}, {1.0, 2.0});
  {
    NoGradGuard no_grad;
    EXPECT_FALSE(GradMode::enabled());
    EXPECT_FALSE(square(x).requires_grad());
    {
      GradModeGuard enable(true);
      EXPECT_TRUE(square(x).requires_grad());
    }
    EXPECT_FALSE(GradMode::enabled());
  }
  EXPECT_TRUE(GradMode::enabled());
  EXPECT_TRUE(square(x).requires_grad());
}

TEST(EngineTest, DetachCutsTheGraph) {
  const TensorD x = leaf({2}, {1.0, 2.0});
  const TensorD y = square(x);
  const TensorD z = add(mul(y.detach(), x), y);  // d/dx = x^2 + 2x
  const auto g = grad<double>({sum(z)}, {x});
  expect_values(g[0], {3.0, 8.0});
  EXPECT_THROW(TensorD(y).set_requires_grad(false), std::logic_error);  // non-leaf
}

TEST(EngineTest, FloatGraphs) {
  TensorF x = TensorF::from_vector({2}, {1.0f, 2.0f});
  x.set_requires_grad(true);
  backward(sum(mul(x, x)));
  EXPECT_FLOAT_EQ(x.grad().data()[0], 2.0f);
  EXPECT_FLOAT_EQ(x.grad().data()[1], 4.0f);
}

TEST(EngineTest, LongChainsDoNotOverflowTheStack) {
  const TensorD x = leaf({1}, {1.0});
  TensorD y = x;
  for (int i = 0; i < 20000; ++i) y = add_scalar(y, 1e-4);
  const auto g = grad<double>({sum(y)}, {x});
  expect_values(g[0], {1.0});
}

}  // namespace
}  // namespace motion
