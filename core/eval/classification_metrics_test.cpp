#include "core/eval/classification_metrics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace motion {
namespace {

TEST(ClassificationMetricsTest, ConfusionRowsAreTrueClasses) {
  const ClassificationMetrics m = classification_metrics({0, 0, 1, 1, 1, 2}, {0, 1, 1, 1, 0, 2}, 3);
  EXPECT_EQ(m.n, 6);
  EXPECT_DOUBLE_EQ(m.accuracy, 4.0 / 6.0);
  EXPECT_EQ(m.confusion[0], (std::vector<int64_t>{1, 1, 0}));
  EXPECT_EQ(m.confusion[1], (std::vector<int64_t>{1, 2, 0}));
  EXPECT_DOUBLE_EQ(m.recall[1], 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(m.recall[2], 1.0);
}

TEST(ClassificationMetricsTest, EmptyClassHasNanRecallAndBadInputThrows) {
  const ClassificationMetrics m = classification_metrics({0}, {0}, 2);
  EXPECT_TRUE(std::isnan(m.recall[1]));
  EXPECT_THROW(classification_metrics({0, 1}, {0}, 2), std::invalid_argument);
  EXPECT_THROW(classification_metrics({2}, {0}, 2), std::invalid_argument);
}

TEST(ClassificationMetricsTest, MeanAndSpread) {
  const MeanAndSpread s = mean_and_spread({1, 2, 3});
  EXPECT_DOUBLE_EQ(s.mean, 2);
  EXPECT_DOUBLE_EQ(s.stddev, 1);
  EXPECT_EQ(s.min, 1);
  EXPECT_EQ(s.max, 3);
}

}  // namespace
}  // namespace motion
