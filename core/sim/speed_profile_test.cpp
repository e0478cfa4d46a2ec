// Beta-bell speed profiles: minimum jerk as the special case a = b = 3,
// asymmetric bells peaking where asked, sums of sub-movements.
#include "core/sim/speed_profile.h"

#include <gtest/gtest.h>

#include <cmath>

namespace motion::sim {
namespace {

TEST(SimSpeedProfileTest, SymmetricBellIsMinimumJerk) {
  const BetaBell bell(3.0, 3.0);
  for (double u = 0.0; u <= 1.0; u += 0.01) {
    const double mj = 10 * std::pow(u, 3) - 15 * std::pow(u, 4) + 6 * std::pow(u, 5);
    EXPECT_NEAR(bell.progress(u), mj, 5e-7) << u;
    EXPECT_NEAR(bell.density(u), 30 * u * u * (1 - u) * (1 - u), 1e-7) << u;
  }
  EXPECT_NEAR(bell.peak_to_mean(), 1.875, 1e-7);
  EXPECT_NEAR(bell.mode(), 0.5, 1e-12);
}

TEST(SimSpeedProfileTest, ShapedBellPeaksEarlyAndIntegratesToOne) {
  const BetaBell bell = BetaBell::from_shape(0.4, 5.0);
  EXPECT_NEAR(bell.mode(), 0.4, 1e-12);
  EXPECT_NEAR(bell.a() + bell.b() - 2.0, 5.0, 1e-12);
  // The density is the derivative of the progress, which rises from 0 to 1.
  double previous = 0;
  for (int i = 1; i < 1000; ++i) {
    const double u = i / 1000.0;
    const double p = bell.progress(u);
    EXPECT_GE(p, previous);
    previous = p;
    const double numeric = (bell.progress(u + 1e-5) - bell.progress(u - 1e-5)) / 2e-5;
    EXPECT_NEAR(numeric, bell.density(u), 2e-4) << u;
  }
  EXPECT_EQ(bell.progress(-0.1), 0.0);
  EXPECT_EQ(bell.progress(1.1), 1.0);
  // I_0.4(3, 4) = sum_{j=3..6} C(6, j) 0.4^j 0.6^(6-j) = 0.45568.
  EXPECT_NEAR(bell.progress(0.4), 0.45568, 5e-7);
  // Extreme modes keep both exponents >= 2.2 (zero speed and acceleration at the ends).
  const BetaBell early = BetaBell::from_shape(0.1, 4.0);
  EXPECT_GE(early.a(), 2.2 - 1e-12);
  EXPECT_GE(early.b(), 2.2 - 1e-12);
  EXPECT_THROW(BetaBell(1.5, 3.0), std::invalid_argument);
}

TEST(SimSpeedProfileTest, ProfileSumsShiftedSubMovements) {
  MovementProfile m;
  m.add(1.0, 2.0, 0.7, BetaBell());
  m.add(2.5, 1.0, 0.3, BetaBell::from_shape(0.35, 4.5));
  EXPECT_DOUBLE_EQ(m.start(), 1.0);
  EXPECT_DOUBLE_EQ(m.end(), 3.5);
  EXPECT_DOUBLE_EQ(m.total(), 1.0);
  EXPECT_EQ(m.value(0.5), 0.0);
  EXPECT_DOUBLE_EQ(m.value(4.0), 1.0);
  EXPECT_NEAR(m.value(2.0), 0.35, 1e-7);  // half of the first, none of the second
  const double t = m.time_at_fraction(0.5);
  EXPECT_NEAR(m.value(t), 0.5, 1e-9);
  EXPECT_NEAR((m.value(2.7 + 1e-6) - m.value(2.7 - 1e-6)) / 2e-6, m.rate(2.7), 1e-4);
  const MovementProfile later = m.shifted(0.25);
  EXPECT_DOUBLE_EQ(later.value(2.25), m.value(2.0));
  EXPECT_THROW(m.add(0.0, 0.0, 1.0, BetaBell()), std::invalid_argument);
}

}  // namespace
}  // namespace motion::sim
