// A natural cubic spline through samples at uniformly spaced knots
// t_i = i * step (i = 0 ... n-1): a piecewise cubic that passes through every
// sample, is twice continuously differentiable (C2), and has zero second
// derivative at both ends. Evaluated outside [0, (n-1) * step] it holds the
// end value. One sample gives a constant, two a straight line.
#pragma once

#include <vector>

namespace motion {

class NaturalCubicSpline {
 public:
  // Throws std::invalid_argument for no sample, a non-finite sample or a step <= 0.
  NaturalCubicSpline(std::vector<double> samples, double step);

  double operator()(double t) const;

 private:
  std::vector<double> y_;
  std::vector<double> second_;  // second derivatives at the knots
  double step_;
};

}  // namespace motion
