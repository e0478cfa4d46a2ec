// Speed profiles of point-to-point movements.
//
// The textbook model of a reaching movement is minimum jerk (Flash & Hogan
// 1985, J Neurosci 5(7):1688-1703): progress s(u) = 10u^3 - 15u^4 + 6u^5 of
// the normalised time u, a symmetric bell-shaped speed 30 u^2 (1-u)^2 that
// peaks at u = 0.5 with peak / mean = 1.875. Real movements are more varied
// and usually peak earlier, with a longer deceleration phase when the end
// point needs precision (Marteniuk et al. 1987, Can J Psychol 41(3):365-378);
// the drinking movements of ../shared/data/vicon-ue-adl/README.md peak at a
// median 0.41 of their duration.
//
// BetaBell generalises minimum jerk: the speed is the beta density
//   ds/du = u^(a-1) (1-u)^(b-1) / B(a, b),
// which is exactly minimum jerk for a = b = 3. It is parameterised by its
// mode m (the time to peak as a fraction of the duration) and its sharpness
// k = a + b - 2 (a = 1 + m k, b = 1 + (1 - m) k): larger k is a narrower,
// higher peak. Both exponents are kept >= 2.2 so speed and acceleration start
// and end at zero. s(u), the regularised incomplete beta function, is
// tabulated once per bell (64 intervals, 3-point Gauss-Legendre each) and
// interpolated with cubic Hermite segments using the exact density as slope,
// so s is C1 and matches the exact incomplete beta function to ~1e-7.
//
// MovementProfile sums weighted, time-shifted bells (sub-movements): a lift
// that blends into a carry, or a carry with a hand-off in the middle. Its
// value rises monotonically from 0 to the sum of the weights.
#pragma once

#include <vector>

namespace motion::sim {

class BetaBell {
 public:
  BetaBell() : BetaBell(3.0, 3.0) {}  // minimum jerk
  BetaBell(double a, double b);
  // time_to_peak in (0, 1), sharpness k = a + b - 2 (4 = minimum jerk).
  static BetaBell from_shape(double time_to_peak, double sharpness);

  double a() const { return a_; }
  double b() const { return b_; }
  double mode() const { return (a_ - 1.0) / (a_ + b_ - 2.0); }
  double peak_to_mean() const { return density(mode()); }  // over the whole movement

  double density(double u) const;   // ds/du, 0 outside (0, 1)
  double progress(double u) const;  // s(u), 0 before 0 and 1 after 1

 private:
  static constexpr int kIntervals = 64;
  double a_, b_;
  double log_norm_ = 0;          // -log B(a, b), from the tabulated integral
  std::vector<double> table_;    // s at u = i / kIntervals
  std::vector<double> density_;  // ds/du at the same nodes
};

class MovementProfile {
 public:
  // A sub-movement starting at `start` (s), lasting `duration` (s), adding
  // `amplitude` to the value with the given bell.
  void add(double start, double duration, double amplitude, const BetaBell& bell);
  bool empty() const { return parts_.empty(); }

  double value(double t) const;  // sum of amplitude * progress((t - start) / duration)
  double rate(double t) const;   // d value / dt
  double start() const;          // first start (0 when empty)
  double end() const;            // last end (0 when empty)
  double total() const;          // sum of amplitudes
  // The same profile `dt` seconds later.
  MovementProfile shifted(double dt) const;
  // The first time the value reaches `fraction` of the total (bisection).
  double time_at_fraction(double fraction) const;

 private:
  struct Part {
    double start, duration, amplitude;
    BetaBell bell;
  };
  std::vector<Part> parts_;
};

}  // namespace motion::sim
