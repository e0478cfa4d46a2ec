// Finite-difference checks of the engine's analytic gradients (float64), in
// the spirit of PyTorch's gradcheck / gradgradcheck.
//
// check_gradients(f, inputs) draws a random grad_output v of f's output shape
// and compares, for every element j of every input i,
//   analytic:  (J_i^T v)_j                       via motion::grad
//   numeric:   (<f(x + eps e_j), v> - <f(x - eps e_j), v>) / (2 eps)
// An element passes when |analytic - numeric| <= atol + rtol * |numeric|.
//
// check_second_order(f, inputs) checks the gradient of the gradient: with
// g(x, v) = grad(f(x), inputs, v, create_graph = true) and random u_i it runs
// check_gradients on (x, v) -> sum_i <g_i(x, v), u_i>, so every backward rule
// must itself be differentiable (in x and in the upstream gradient v) and
// correctly differentiated. In its messages, input number inputs.size() is v.
//
// Usage: EXPECT_TRUE(result.ok) << result.message;
#pragma once

#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "core/tensor/tensor.h"

namespace motion::test {

using TensorFunction = std::function<TensorD(const std::vector<TensorD>&)>;

struct GradcheckOptions {
  double eps = 1e-6;     // finite-difference step
  double atol = 1e-7;    // absolute tolerance
  double rtol = 1e-5;    // relative tolerance (to |numeric|)
  uint64_t seed = 1234;  // seed of the random grad_output (and u for second order)
};

struct GradcheckResult {
  bool ok = true;
  double max_abs_error = 0;  // over all checked elements
  int64_t checked_elements = 0;
  std::string message;  // the first failure (input, element, values), or a summary
};

GradcheckResult check_gradients(const TensorFunction& f, const std::vector<TensorD>& inputs,
                                const GradcheckOptions& options = {});
GradcheckResult check_gradients(const TensorFunction& f, const std::vector<TensorD>& inputs, double eps,
                                double atol = 1e-7, double rtol = 1e-5);

GradcheckResult check_second_order(const TensorFunction& f, const std::vector<TensorD>& inputs,
                                   const GradcheckOptions& options = {});
GradcheckResult check_second_order(const TensorFunction& f, const std::vector<TensorD>& inputs, double eps,
                                   double atol = 1e-7, double rtol = 1e-5);

// check_gradients, then (if it passed) check_second_order; the first failure.
GradcheckResult check_first_and_second_order(const TensorFunction& f, const std::vector<TensorD>& inputs,
                                             const GradcheckOptions& options = {});

// Random test data (float64).
TensorD random_uniform(const Shape& shape, std::mt19937_64& rng, double low = -1.0, double high = 1.0);
// Uniform magnitudes in [min_magnitude, max_magnitude] with random sign: keeps
// relu-like kinks at least min_magnitude away.
TensorD random_away_from_zero(const Shape& shape, std::mt19937_64& rng, double min_magnitude = 0.1,
                              double max_magnitude = 1.0);

// Largest |a_i - b_i|; throws std::invalid_argument if the shapes differ.
double max_abs_difference(const TensorD& a, const TensorD& b);

}  // namespace motion::test

#include <gtest/gtest.h>

namespace motion::test {

// gtest form of check_first_and_second_order:
//   EXPECT_TRUE(gradients_are_correct(f, {x, w}));
inline ::testing::AssertionResult gradients_are_correct(const TensorFunction& f, const std::vector<TensorD>& inputs,
                                                        const GradcheckOptions& options = {}) {
  const GradcheckResult result = check_first_and_second_order(f, inputs, options);
  if (result.ok) return ::testing::AssertionSuccess() << result.message;
  return ::testing::AssertionFailure() << result.message;
}

}  // namespace motion::test

namespace motion::test {

// The elements of a tensor, row-major, for EXPECT_EQ / ElementsAre.
template <typename T>
std::vector<T> to_vector(const Tensor<T>& t) {
  return std::vector<T>(t.data(), t.data() + t.numel());
}

}  // namespace motion::test
