#include "tests/support/gradcheck.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/autograd/engine.h"
#include "core/autograd/grad_mode.h"
#include "core/ops/elementwise.h"
#include "core/ops/reduction.h"

namespace motion::test {
namespace {

// Fresh leaves (own storage) that require grad, so f can be evaluated and
// differentiated at perturbed points without touching the caller's tensors.
std::vector<TensorD> make_leaves(const std::vector<TensorD>& inputs) {
  std::vector<TensorD> leaves;
  leaves.reserve(inputs.size());
  for (const auto& input : inputs) {
    if (!input.defined()) throw std::invalid_argument("gradcheck: undefined input");
    TensorD leaf = input.clone();
    leaf.set_requires_grad(true);
    leaves.push_back(leaf);
  }
  return leaves;
}

double dot(const TensorD& a, const TensorD& b) { return (a.vec() * b.vec()).sum(); }

// "(i, j, k)" of flat element `flat` in `shape`.
std::string multi_index(const Shape& shape, int64_t flat) {
  Shape index(shape.size());
  for (std::size_t d = shape.size(); d-- > 0;) {
    index[d] = shape[d] == 0 ? 0 : flat % shape[d];
    flat = shape[d] == 0 ? 0 : flat / shape[d];
  }
  return shape_to_string(index);
}

bool within_tolerance(double analytic, double numeric, const GradcheckOptions& o) {
  const double error = std::abs(analytic - numeric);
  return std::isfinite(analytic) && std::isfinite(numeric) && error <= o.atol + o.rtol * std::abs(numeric);
}

}  // namespace

TensorD random_uniform(const Shape& shape, std::mt19937_64& rng, double low, double high) {
  std::uniform_real_distribution<double> uniform(low, high);
  TensorD t = TensorD::empty(shape);
  for (int64_t i = 0; i < t.numel(); ++i) t.data()[i] = uniform(rng);
  return t;
}

TensorD random_away_from_zero(const Shape& shape, std::mt19937_64& rng, double min_magnitude, double max_magnitude) {
  std::uniform_real_distribution<double> magnitude(min_magnitude, max_magnitude);
  std::bernoulli_distribution negative(0.5);
  TensorD t = TensorD::empty(shape);
  for (int64_t i = 0; i < t.numel(); ++i) t.data()[i] = negative(rng) ? -magnitude(rng) : magnitude(rng);
  return t;
}

double max_abs_difference(const TensorD& a, const TensorD& b) {
  if (a.shape() != b.shape()) {
    throw std::invalid_argument("max_abs_difference of shapes " + shape_to_string(a.shape()) + " and " +
                                shape_to_string(b.shape()));
  }
  if (a.numel() == 0) return 0;
  return (a.vec() - b.vec()).abs().maxCoeff();
}

GradcheckResult check_gradients(const TensorFunction& f, const std::vector<TensorD>& inputs,
                                const GradcheckOptions& options) {
  GradModeGuard grad_mode(true);
  GradcheckResult result;
  auto fail = [&result](const std::string& message) {
    result.ok = false;
    result.message = message;
    return result;
  };

  std::vector<TensorD> leaves = make_leaves(inputs);
  const TensorD output = f(leaves);
  if (!output.defined()) return fail("gradcheck: f returned an undefined tensor");
  const Shape output_shape = output.shape();
  const std::vector<double> output_values = output.to_vector();

  std::mt19937_64 rng(options.seed);
  const TensorD grad_output = random_uniform(output_shape, rng);
  const std::vector<TensorD> analytic = grad<double>({output}, leaves, {grad_output}, false);
  // The differentiable (create_graph) pass must give the same values.
  {
    const TensorD output_again = f(leaves);
    const std::vector<TensorD> analytic_graph = grad<double>({output_again}, leaves, {grad_output}, true);
    for (std::size_t i = 0; i < leaves.size(); ++i) {
      const double difference = max_abs_difference(analytic[i], analytic_graph[i]);
      if (!(difference <= options.atol)) {
        std::ostringstream message;
        message << "input " << i << ": gradients with create_graph=true differ from create_graph=false by "
                << difference;
        return fail(message.str());
      }
    }
  }

  // <f(x), v> at the current (perturbed) leaf values.
  auto projected_output = [&]() {
    const TensorD y = f(leaves);
    if (y.shape() != output_shape) {
      throw std::logic_error("gradcheck: f changed its output shape to " + shape_to_string(y.shape()));
    }
    return dot(y, grad_output);
  };
  {
    const TensorD y = f(leaves);
    if (y.to_vector() != output_values) return fail("gradcheck: f is not deterministic (two calls differ)");
  }

  int64_t failures = 0;
  for (std::size_t i = 0; i < leaves.size(); ++i) {
    double* values = leaves[i].data();
    const double* analytic_values = analytic[i].data();
    for (int64_t j = 0; j < leaves[i].numel(); ++j) {
      const double original = values[j];
      values[j] = original + options.eps;
      const double plus = projected_output();
      values[j] = original - options.eps;
      const double minus = projected_output();
      values[j] = original;
      const double numeric = (plus - minus) / (2 * options.eps);
      const double error = std::abs(analytic_values[j] - numeric);
      result.max_abs_error =
          std::max(result.max_abs_error, std::isfinite(error) ? error : std::numeric_limits<double>::infinity());
      ++result.checked_elements;
      if (!within_tolerance(analytic_values[j], numeric, options)) {
        if (failures++ == 0) {
          std::ostringstream message;
          message.precision(10);
          message << "gradient mismatch for input " << i << " (shape " << shape_to_string(leaves[i].shape())
                  << ") element " << j << " " << multi_index(leaves[i].shape(), j) << ": analytic "
                  << analytic_values[j] << ", numeric " << numeric << ", |difference| " << error << " > tolerance "
                  << options.atol + options.rtol * std::abs(numeric);
          result.message = message.str();
        }
      }
    }
  }
  if (failures > 0) {
    result.ok = false;
    result.message +=
        " (" + std::to_string(failures) + " of " + std::to_string(result.checked_elements) + " elements failed)";
  } else {
    std::ostringstream message;
    message << "ok: " << result.checked_elements << " elements, max |error| " << result.max_abs_error;
    result.message = message.str();
  }
  return result;
}

GradcheckResult check_gradients(const TensorFunction& f, const std::vector<TensorD>& inputs, double eps, double atol,
                                double rtol) {
  GradcheckOptions options;
  options.eps = eps;
  options.atol = atol;
  options.rtol = rtol;
  return check_gradients(f, inputs, options);
}

GradcheckResult check_second_order(const TensorFunction& f, const std::vector<TensorD>& inputs,
                                   const GradcheckOptions& options) {
  GradModeGuard grad_mode(true);
  std::vector<TensorD> leaves = make_leaves(inputs);
  const TensorD output = f(leaves);
  if (!output.defined()) return GradcheckResult{false, 0, 0, "gradgradcheck: f returned an undefined tensor"};

  std::mt19937_64 rng(options.seed ^ 0x9e3779b97f4a7c15ULL);
  std::vector<TensorD> extended_inputs = inputs;  // x..., then the grad_output v
  extended_inputs.push_back(random_uniform(output.shape(), rng));
  std::vector<TensorD> projections;  // u_i
  for (const auto& input : inputs) projections.push_back(random_uniform(input.shape(), rng));

  // (x, v) -> sum_i <grad_i(<f(x), v>), u_i>; differentiating it in v checks
  // that the backward rules are differentiable in their upstream gradient too.
  const std::size_t count = inputs.size();
  const TensorFunction projected_gradient = [f, projections, count](const std::vector<TensorD>& x_and_v) {
    const std::vector<TensorD> x(x_and_v.begin(), x_and_v.begin() + static_cast<std::ptrdiff_t>(count));
    const TensorD y = f(x);
    const std::vector<TensorD> gradients = grad<double>({y}, x, {x_and_v[count]}, true);
    TensorD total = TensorD::scalar(0.0);
    for (std::size_t i = 0; i < gradients.size(); ++i) total = add(total, sum(mul(gradients[i], projections[i])));
    return total;
  };
  GradcheckOptions inner = options;
  inner.seed = options.seed + 1;
  GradcheckResult result = check_gradients(projected_gradient, extended_inputs, inner);
  result.message = "second order (input " + std::to_string(count) + " is the grad_output): " + result.message;
  return result;
}

GradcheckResult check_second_order(const TensorFunction& f, const std::vector<TensorD>& inputs, double eps, double atol,
                                   double rtol) {
  GradcheckOptions options;
  options.eps = eps;
  options.atol = atol;
  options.rtol = rtol;
  return check_second_order(f, inputs, options);
}

GradcheckResult check_first_and_second_order(const TensorFunction& f, const std::vector<TensorD>& inputs,
                                             const GradcheckOptions& options) {
  GradcheckResult first = check_gradients(f, inputs, options);
  if (!first.ok) return first;
  return check_second_order(f, inputs, options);
}

}  // namespace motion::test
