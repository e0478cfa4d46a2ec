#include "core/animation/natural_cubic_spline.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace motion {

// The knots' second derivatives M solve, for uniform knots,
//   M[i-1] + 4 M[i] + M[i+1] = 6 (y[i-1] - 2 y[i] + y[i+1]) / step^2,
// with M[0] = M[n-1] = 0 (the natural end conditions); the tridiagonal
// system is solved by the Thomas algorithm.
NaturalCubicSpline::NaturalCubicSpline(std::vector<double> samples, double step)
    : y_(std::move(samples)), second_(y_.size(), 0.0), step_(step) {
  if (y_.empty()) throw std::invalid_argument("natural cubic spline: no sample");
  if (!(step > 0) || !std::isfinite(step)) throw std::invalid_argument("natural cubic spline: step must be > 0");
  if (!std::all_of(y_.begin(), y_.end(), [](double v) { return std::isfinite(v); })) {
    throw std::invalid_argument("natural cubic spline: a sample is not finite");
  }
  const std::size_t n = y_.size();
  if (n < 3) return;
  const std::size_t m = n - 2;  // unknowns M[1] ... M[n-2]
  std::vector<double> c(m, 0.0), d(m, 0.0);
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t i = k + 1;
    const double rhs = 6.0 * (y_[i - 1] - 2.0 * y_[i] + y_[i + 1]) / (step * step);
    const double denominator = 4.0 - (k > 0 ? c[k - 1] : 0.0);
    c[k] = 1.0 / denominator;
    d[k] = (rhs - (k > 0 ? d[k - 1] : 0.0)) / denominator;
  }
  for (std::size_t k = m; k-- > 0;) second_[k + 1] = d[k] - (k + 1 < m ? c[k] * second_[k + 2] : 0.0);
}

double NaturalCubicSpline::operator()(double t) const {
  const std::size_t n = y_.size();
  if (n == 1) return y_[0];
  const double x = std::clamp(t / step_, 0.0, static_cast<double>(n - 1));
  const std::size_t i = std::min(static_cast<std::size_t>(x), n - 2);
  const double b = x - static_cast<double>(i), a = 1.0 - b;
  const double h2 = step_ * step_ / 6.0;
  return a * y_[i] + b * y_[i + 1] + ((a * a * a - a) * second_[i] + (b * b * b - b) * second_[i + 1]) * h2;
}

}  // namespace motion
