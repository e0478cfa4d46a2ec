#include "core/eval/sample_moments.h"

#include <gtest/gtest.h>

#include <cmath>

namespace motion {
namespace {

TEST(SampleMomentsTest, MeanAndUnbiasedVariance) {
  EXPECT_DOUBLE_EQ(sample_mean({1.0, 2.0, 6.0}), 3.0);
  EXPECT_DOUBLE_EQ(sample_variance({1.0, 2.0, 6.0}), (4.0 + 1.0 + 9.0) / 2.0);
  EXPECT_DOUBLE_EQ(sample_variance({5.0, 5.0}), 0.0);
}

TEST(SampleMomentsTest, TooFewValuesGiveNaN) {
  EXPECT_TRUE(std::isnan(sample_mean({})));
  EXPECT_TRUE(std::isnan(sample_variance({})));
  EXPECT_TRUE(std::isnan(sample_variance({1.0})));
  EXPECT_DOUBLE_EQ(sample_mean({-2.5}), -2.5);
}

}  // namespace
}  // namespace motion
