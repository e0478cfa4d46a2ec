#include "core/sim/speed_profile.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace motion::sim {
namespace {

// 3-point Gauss-Legendre nodes and weights on [-1, 1] (exact for degree 5).
constexpr std::array<double, 3> kNodes = {-0.7745966692414834, 0.0, 0.7745966692414834};
constexpr std::array<double, 3> kWeights = {0.5555555555555556, 0.8888888888888888, 0.5555555555555556};

double unnormalised_density(double a, double b, double u) {
  if (u <= 0.0 || u >= 1.0) return 0.0;
  return std::exp((a - 1.0) * std::log(u) + (b - 1.0) * std::log1p(-u));
}

}  // namespace

BetaBell::BetaBell(double a, double b) : a_(a), b_(b) {
  if (!(a >= 2.0 && b >= 2.0 && a < 200.0 && b < 200.0))
    throw std::invalid_argument("BetaBell: exponents must be in [2, 200)");
  table_.assign(kIntervals + 1, 0.0);
  const double h = 1.0 / kIntervals;
  double acc = 0;
  for (int i = 0; i < kIntervals; ++i) {
    const double mid = (i + 0.5) * h;
    double sum = 0;
    for (std::size_t k = 0; k < kNodes.size(); ++k)
      sum += kWeights[k] * unnormalised_density(a_, b_, mid + 0.5 * h * kNodes[k]);
    acc += 0.5 * h * sum;
    table_[static_cast<std::size_t>(i + 1)] = acc;
  }
  for (double& v : table_) v /= acc;
  log_norm_ = -std::log(acc);
  density_.resize(kIntervals + 1);
  for (int i = 0; i <= kIntervals; ++i) density_[static_cast<std::size_t>(i)] = density(i * h);
}

BetaBell BetaBell::from_shape(double time_to_peak, double sharpness) {
  const double m = std::clamp(time_to_peak, 0.05, 0.95);
  // Both exponents >= 2.2: raise the sharpness if the mode is extreme.
  const double k = std::max({sharpness, 1.2 / m, 1.2 / (1.0 - m)});
  return BetaBell(1.0 + m * k, 1.0 + (1.0 - m) * k);
}

double BetaBell::density(double u) const {
  if (u <= 0.0 || u >= 1.0) return 0.0;
  return std::exp(log_norm_ + (a_ - 1.0) * std::log(u) + (b_ - 1.0) * std::log1p(-u));
}

double BetaBell::progress(double u) const {
  if (u <= 0.0) return 0.0;
  if (u >= 1.0) return 1.0;
  const double h = 1.0 / kIntervals;
  const int i = std::min(static_cast<int>(u / h), kIntervals - 1);
  const double u0 = i * h;
  const double x = (u - u0) / h;
  const double p0 = table_[static_cast<std::size_t>(i)];
  const double p1 = table_[static_cast<std::size_t>(i + 1)];
  const double m0 = density_[static_cast<std::size_t>(i)] * h;
  const double m1 = density_[static_cast<std::size_t>(i + 1)] * h;
  // Cubic Hermite basis.
  const double x2 = x * x, x3 = x2 * x;
  const double v = (2 * x3 - 3 * x2 + 1) * p0 + (x3 - 2 * x2 + x) * m0 + (-2 * x3 + 3 * x2) * p1 + (x3 - x2) * m1;
  return std::clamp(v, 0.0, 1.0);
}

void MovementProfile::add(double start, double duration, double amplitude, const BetaBell& bell) {
  if (!(duration > 0)) throw std::invalid_argument("MovementProfile::add: duration must be positive");
  parts_.push_back({start, duration, amplitude, bell});
}

double MovementProfile::value(double t) const {
  double v = 0;
  for (const Part& p : parts_) v += p.amplitude * p.bell.progress((t - p.start) / p.duration);
  return v;
}

double MovementProfile::rate(double t) const {
  double v = 0;
  for (const Part& p : parts_) v += p.amplitude * p.bell.density((t - p.start) / p.duration) / p.duration;
  return v;
}

double MovementProfile::start() const {
  if (parts_.empty()) return 0;
  double s = parts_.front().start;
  for (const Part& p : parts_) s = std::min(s, p.start);
  return s;
}

double MovementProfile::end() const {
  if (parts_.empty()) return 0;
  double e = parts_.front().start + parts_.front().duration;
  for (const Part& p : parts_) e = std::max(e, p.start + p.duration);
  return e;
}

double MovementProfile::total() const {
  double s = 0;
  for (const Part& p : parts_) s += p.amplitude;
  return s;
}

MovementProfile MovementProfile::shifted(double dt) const {
  MovementProfile m = *this;
  for (Part& p : m.parts_) p.start += dt;
  return m;
}

double MovementProfile::time_at_fraction(double fraction) const {
  double lo = start(), hi = end();
  const double target = fraction * total();
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (value(mid) < target)
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace motion::sim
