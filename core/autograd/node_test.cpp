// motion::record and the finite-difference checker itself: the checker must
// pass correct custom ops and fail ones whose backward is wrong, at first and
// at second order, so that it cannot pass silently.
#include "core/autograd/node.h"

#include <gtest/gtest.h>

#include <random>

#include "core/ops/ops.h"
#include "tests/support/gradcheck.h"

namespace motion {
namespace {

using test::check_gradients;
using test::check_second_order;

// y = x^3 with a configurable backward.
enum class CubeBackward { kCorrect, kWrongFactor, kNotDifferentiable };

TensorD cube(const TensorD& x, CubeBackward rule) {
  TensorD y = TensorD::empty(x.shape());
  y.vec() = x.vec().cube();
  return record<double>(y, "cube", {x}, [x, rule](const TensorD& g, const std::vector<bool>&) {
    switch (rule) {
      case CubeBackward::kCorrect:
        return std::vector<TensorD>{mul(g, mul_scalar(square(x), 3.0))};
      case CubeBackward::kWrongFactor:
        return std::vector<TensorD>{mul(g, mul_scalar(square(x), 2.0))};
      case CubeBackward::kNotDifferentiable:  // right values, but 3 x^2 is treated as a constant
        break;
    }
    TensorD slope = TensorD::empty(x.shape());
    slope.vec() = 3.0 * x.vec().square();
    return std::vector<TensorD>{mul_constant(g, slope)};
  });
}

TEST(RecordTest, RecordsOnlyWhenAnInputRequiresGrad) {
  TensorD x = TensorD::from_vector({2}, {1.0, 2.0});
  EXPECT_FALSE(cube(x, CubeBackward::kCorrect).requires_grad());
  x.set_requires_grad(true);
  const TensorD y = cube(x, CubeBackward::kCorrect);
  ASSERT_TRUE(y.requires_grad());
  ASSERT_TRUE(y.grad_fn());
  EXPECT_EQ(y.grad_fn()->name(), "cube");
  EXPECT_FALSE(y.is_leaf());
  {
    NoGradGuard no_grad;
    EXPECT_FALSE(cube(x, CubeBackward::kCorrect).requires_grad());
  }
  EXPECT_TRUE(cube(x, CubeBackward::kCorrect).requires_grad());
}

TEST(GradcheckTest, PassesACorrectCustomOp) {
  std::mt19937_64 rng(1);
  const TensorD x = test::random_uniform({3, 2}, rng);
  const auto f = [](const std::vector<TensorD>& in) { return cube(in[0], CubeBackward::kCorrect); };
  const auto first = check_gradients(f, {x});
  EXPECT_TRUE(first.ok) << first.message;
  EXPECT_EQ(first.checked_elements, 6);
  const auto second = check_second_order(f, {x});
  EXPECT_TRUE(second.ok) << second.message;
}

TEST(GradcheckTest, FailsOnAWrongFirstDerivative) {
  std::mt19937_64 rng(2);
  const TensorD x = test::random_uniform({4}, rng, 0.5, 1.5);
  const auto result =
      check_gradients([](const std::vector<TensorD>& in) { return cube(in[0], CubeBackward::kWrongFactor); }, {x});
  EXPECT_FALSE(result.ok);
  EXPECT_GT(result.max_abs_error, 0.1);
  EXPECT_NE(result.message.find("input 0"), std::string::npos) << result.message;
  EXPECT_NE(result.message.find("element"), std::string::npos) << result.message;
}

TEST(GradcheckTest, FailsOnlyOnTheInputWithTheWrongGradient) {
  std::mt19937_64 rng(3);
  const TensorD a = test::random_uniform({2, 2}, rng, 0.5, 1.5);
  const TensorD b = test::random_uniform({2, 2}, rng, 0.5, 1.5);
  // a is differentiated correctly, b through the broken cube.
  const auto result = check_gradients(
      [](const std::vector<TensorD>& in) { return add(square(in[0]), cube(in[1], CubeBackward::kWrongFactor)); },
      {a, b});
  EXPECT_FALSE(result.ok);
  EXPECT_NE(result.message.find("input 1"), std::string::npos) << result.message;
}

TEST(GradcheckTest, SecondOrderFailsOnANonDifferentiableBackward) {
  std::mt19937_64 rng(4);
  const TensorD x = test::random_uniform({5}, rng, 0.5, 1.5);
  const auto f = [](const std::vector<TensorD>& in) { return cube(in[0], CubeBackward::kNotDifferentiable); };
  const auto first = check_gradients(f, {x});
  EXPECT_TRUE(first.ok) << first.message;  // the values are right...
  const auto second = check_second_order(f, {x});
  EXPECT_FALSE(second.ok);  // ...but the gradient of the gradient is not
  EXPECT_NE(second.message.find("second order"), std::string::npos) << second.message;
}

TEST(GradcheckTest, FailsWhenTheBackwardIgnoresTheUpstreamGradient) {
  std::mt19937_64 rng(5);
  const TensorD x = test::random_uniform({3}, rng);
  // y = 2x whose backward returns 2 * ones for any g: right only for g == 1.
  const auto f = [](const std::vector<TensorD>& in) {
    const TensorD& v = in[0];
    return record<double>(
        mul_scalar(v.detach(), 2.0), "broken_double", {v},
        [v](const TensorD&, const std::vector<bool>&) { return std::vector<TensorD>{TensorD::full(v.shape(), 2.0)}; });
  };
  EXPECT_FALSE(check_gradients(f, {x}).ok);
}

TEST(GradcheckTest, ReportsNonDeterministicFunctions) {
  std::mt19937_64 rng(6);
  const TensorD x = test::random_uniform({3}, rng);
  auto calls = std::make_shared<int>(0);
  const auto result = check_gradients(
      [calls](const std::vector<TensorD>& in) { return add_scalar(in[0], static_cast<double>((*calls)++)); }, {x});
  EXPECT_FALSE(result.ok);
  EXPECT_NE(result.message.find("deterministic"), std::string::npos) << result.message;
}

TEST(GradcheckTest, DoesNotModifyTheCallersInputs) {
  std::mt19937_64 rng(7);
  const TensorD x = test::random_uniform({3}, rng);
  const std::vector<double> before = x.to_vector();
  check_second_order([](const std::vector<TensorD>& in) { return square(in[0]); }, {x});
  EXPECT_EQ(x.to_vector(), before);
  EXPECT_FALSE(x.requires_grad());
}

}  // namespace
}  // namespace motion
