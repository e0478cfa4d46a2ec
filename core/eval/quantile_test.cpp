// Quantiles on samples whose answers are known.
#include "core/eval/quantile.h"

#include <gtest/gtest.h>

#include <cmath>

namespace motion {
namespace {

TEST(QuantileTest, InterpolatesBetweenOrderStatistics) {
  std::vector<double> v;
  for (int i = 100; i >= 0; --i) v.push_back(i);
  EXPECT_DOUBLE_EQ(quantile(v, 0.5), 50.0);
  EXPECT_DOUBLE_EQ(quantile(v, 0.95), 95.0);
  EXPECT_DOUBLE_EQ(quantile({1.0, 2.0}, 0.5), 1.5);
  EXPECT_DOUBLE_EQ(quantile({1.0, 2.0, 4.0, 8.0}, 0.95), 4.0 + 0.85 * 4.0);  // at 2.85
}

TEST(QuantileTest, ClampsTheLevelAndAnEmptySampleHasNone) {
  EXPECT_DOUBLE_EQ(quantile({3.0, 1.0, 2.0}, -1.0), 1.0);
  EXPECT_DOUBLE_EQ(quantile({3.0, 1.0, 2.0}, 2.0), 3.0);
  EXPECT_DOUBLE_EQ(quantile({7.0}, 0.3), 7.0);
  EXPECT_TRUE(std::isnan(quantile({}, 0.5)));
}

}  // namespace
}  // namespace motion
