#include "core/eval/feature_metrics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/random/random.h"

namespace motion {
namespace {

TEST(FeatureMetricsTest, FrechetDistance) {
  Eigen::MatrixXd a(200, 3);
  Rng rng(1);
  for (int i = 0; i < a.rows(); ++i)
    for (int j = 0; j < a.cols(); ++j) a(i, j) = standard_normal(rng) * (j + 1);
  EXPECT_NEAR(frechet_distance(a, a), 0.0, 1e-8);
  Eigen::MatrixXd shifted = a;
  shifted.col(0).array() += 2.0;
  EXPECT_NEAR(frechet_distance(a, shifted), 4.0, 1e-6);  // covariance unchanged: |delta mu|^2
  EXPECT_GT(frechet_distance(a, 1.5 * a), 0.1);
  // 1-D by hand: (mu1 - mu2)^2 + v1 + v2 - 2 sqrt(v1 v2).
  Eigen::MatrixXd x(4, 1), y(3, 1);
  x << 1, 2, 3, 4;  // mean 2.5, unbiased variance 5/3
  y << 0, 0, 3;     // mean 1, variance 3
  const double v1 = 5.0 / 3.0, v2 = 3.0;
  EXPECT_NEAR(frechet_distance(x, y), 1.5 * 1.5 + v1 + v2 - 2 * std::sqrt(v1 * v2), 1e-12);
}

TEST(FeatureMetricsTest, DiversityAndMultimodality) {
  Eigen::MatrixXd f(4, 1);
  f << 0, 1, 10, 11;
  EXPECT_NEAR(feature_multimodality(f, {0, 0, 1, 1}, 20, 1), 1.0, 1e-12);
  const double d = feature_diversity(f, 200, 1);
  EXPECT_GT(d, 1.0);
  EXPECT_LT(d, 11.0);
}

}  // namespace
}  // namespace motion
