// The natural cubic spline: through every sample, C2 inside, straight at the
// ends, exact on straight lines; bad input refused.
#include "core/animation/natural_cubic_spline.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace motion {
namespace {

TEST(NaturalCubicSplineTest, PassesThroughEverySampleAndHoldsTheEnds) {
  const std::vector<double> y = {0.0, 1.0, -0.5, 2.0, 0.25, 0.75};
  const NaturalCubicSpline s(y, 0.1);
  for (std::size_t i = 0; i < y.size(); ++i) EXPECT_NEAR(s(0.1 * static_cast<double>(i)), y[i], 1e-12);
  EXPECT_DOUBLE_EQ(s(-1.0), y.front());
  EXPECT_DOUBLE_EQ(s(10.0), y.back());
}

TEST(NaturalCubicSplineTest, IsExactOnAStraightLine) {
  std::vector<double> y;
  for (int i = 0; i < 7; ++i) y.push_back(0.3 + 0.7 * i);
  const NaturalCubicSpline s(y, 0.5);
  for (double t = 0; t <= 3.0; t += 0.0625) EXPECT_NEAR(s(t), 0.3 + 0.7 * (t / 0.5), 1e-12);
}

TEST(NaturalCubicSplineTest, FirstAndSecondDerivativesAreContinuousAtKnotsAndTheEndsAreStraight) {
  const std::vector<double> y = {0.0, 1.0, 0.0, -1.0, 0.5, 0.0};
  const double step = 0.2, h = 1e-4;
  const NaturalCubicSpline s(y, step);
  // One-sided second-order differences, from one side of a knot only.
  const auto d1 = [&](double t, double dir) {
    return dir * (-3 * s(t) + 4 * s(t + dir * h) - s(t + 2 * dir * h)) / (2 * h);
  };
  const auto d2 = [&](double t, double dir) { return (s(t + 2 * dir * h) - 2 * s(t + dir * h) + s(t)) / (h * h); };
  for (int i = 1; i + 1 < static_cast<int>(y.size()); ++i) {
    const double t = step * i;
    EXPECT_NEAR(d1(t, -1), d1(t, +1), 1e-3) << "knot " << i;
    EXPECT_NEAR(d2(t, -1), d2(t, +1), 0.5) << "knot " << i;
  }
  EXPECT_NEAR(d2(0, +1), 0, 0.5);
  EXPECT_NEAR(d2(step * 5, -1), 0, 0.5);
  // A kink the linear interpolation would have: the spline's curvature is not zero inside.
  EXPECT_GT(std::abs(d2(step, +1)), 10);
}

TEST(NaturalCubicSplineTest, OneOrTwoSamples) {
  EXPECT_DOUBLE_EQ(NaturalCubicSpline({2.5}, 1)(0.7), 2.5);
  EXPECT_DOUBLE_EQ(NaturalCubicSpline({0, 4}, 2)(0.5), 1.0);
}

TEST(NaturalCubicSplineTest, RefusesBadInput) {
  EXPECT_THROW(NaturalCubicSpline({}, 1), std::invalid_argument);
  EXPECT_THROW(NaturalCubicSpline({1, 2}, 0), std::invalid_argument);
  EXPECT_THROW(NaturalCubicSpline({1, std::numeric_limits<double>::quiet_NaN()}, 1), std::invalid_argument);
}

}  // namespace
}  // namespace motion
