// The duration's motion term: it learns a real dependence of log-duration on
// the bowl's path across held-out groups, stays inactive when there is none,
// ignores the body markers, and refuses malformed input.
#include "core/generate/duration_regression.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "core/random/random.h"

namespace motion {
namespace {

using ::testing::HasSubstr;

constexpr int64_t kBowlColumn = 45;  // BOWL x in a 48-column frame

struct SyntheticSet {
  std::vector<std::vector<float>> motions;
  std::vector<DurationRegressionSample> samples;
};

// `per_group` samples in each of `groups` groups over 2 cells: normal motions;
// log d = cell mean + slope * (bowl x at frame 10) + noise. When
// `body_slope` != 0 a body column (0) also drives the duration, but through a
// per-group value, so it cannot generalise to a new group.
SyntheticSet synthetic_set(double slope, double noise, int groups = 6, int per_group = 40, uint64_t seed = 3) {
  SyntheticSet s;
  Rng rng(seed);
  auto normal = [&rng] { return standard_normal(rng); };
  for (int g = 0; g < groups; ++g) {
    for (int i = 0; i < per_group; ++i) {
      std::vector<float> m(kDurationMotionValues);
      for (float& v : m) v = static_cast<float>(normal());
      const int64_t cell = i % 2;
      const double log_d = (cell == 0 ? 0.7 : 1.0) + slope * m[10 * 48 + kBowlColumn] + noise * normal();
      s.motions.push_back(std::move(m));
      s.samples.push_back({nullptr, cell, std::exp(log_d), "P" + std::to_string(g)});
    }
  }
  for (std::size_t k = 0; k < s.samples.size(); ++k) s.samples[k].motion = s.motions[k].data();
  return s;
}

TEST(DurationRegressionTest, LearnsTheBowlPathsEffectAcrossHeldOutGroups) {
  const SyntheticSet s = synthetic_set(0.2, 0.02);
  const DurationRegression r = fit_duration_regression(s.samples, 2);
  ASSERT_TRUE(r.active());
  EXPECT_EQ(r.folds, 6);
  EXPECT_EQ(r.weights.size(), static_cast<std::size_t>(kDurationFeatures));
  // The cell means alone leave the slope's variance (sd 0.2); the term explains most of it.
  EXPECT_GT(r.cv_rmse_log_cell_only, 0.15);
  EXPECT_LT(r.cv_rmse_log, 0.08);
  EXPECT_DOUBLE_EQ(r.residual_std_log, r.cv_rmse_log);
  // The weight sits on bowl x at frame 10 (feature 10 * 3 + 0).
  EXPECT_NEAR(r.weights[30], 0.2, 0.05);
  std::vector<float> motion(kDurationMotionValues, 0.0f);
  const double base = r.offset_log(motion.data());
  motion[10 * 48 + kBowlColumn] = 1.0f;
  EXPECT_NEAR(r.offset_log(motion.data()) - base, 0.2, 0.05);
  // Body markers are not read at all.
  motion[0] = 50.0f;
  motion[10 * 48 + 3] = -50.0f;
  EXPECT_NEAR(r.offset_log(motion.data()) - base, 0.2, 0.05);
}

TEST(DurationRegressionTest, StaysInactiveWhenTheMotionSaysNothing) {
  const SyntheticSet s = synthetic_set(0.0, 0.1);
  const DurationRegression r = fit_duration_regression(s.samples, 2, {1e3, 1e4});
  // Pure noise: heavy shrinkage cannot beat the cell means by much, and may not beat them at all.
  EXPECT_GE(r.cv_rmse_log, r.cv_rmse_log_cell_only * 0.98);
  const DurationRegression none = fit_duration_regression(s.samples, 2, {1e12});
  EXPECT_FALSE(none.active()) << "an infinitely shrunk term is no better than the cell means";
  std::vector<float> motion(kDurationMotionValues, 1.0f);
  EXPECT_EQ(none.offset_log(motion.data()), 0.0);
}

TEST(DurationRegressionTest, GeneratedOffsetIsCentredPerCell) {
  const SyntheticSet s = synthetic_set(0.2, 0.02);
  DurationRegression r = fit_duration_regression(s.samples, 2);
  std::vector<float> motion(kDurationMotionValues, 0.5f);
  const double raw = r.offset_log(motion.data());
  EXPECT_EQ(r.generated_offset(motion.data(), 1), raw);  // not calibrated
  r.generated_offset_log = {0.1, -0.3};
  EXPECT_DOUBLE_EQ(r.generated_offset(motion.data(), 0), raw - 0.1);
  EXPECT_DOUBLE_EQ(r.generated_offset(motion.data(), 1), raw + 0.3);
}

TEST(DurationRegressionTest, MalformedInputIsRefused) {
  SyntheticSet s = synthetic_set(0.2, 0.02, 2, 4);
  auto error_of = [](const std::vector<DurationRegressionSample>& samples, int64_t cells,
                     const std::vector<double>& lambdas) {
    try {
      fit_duration_regression(samples, cells, lambdas);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  std::vector<DurationRegressionSample> one_group = s.samples;
  for (auto& x : one_group) x.group = "P0";
  EXPECT_THAT(error_of(one_group, 2, {1}), HasSubstr("at least two groups"));
  std::vector<DurationRegressionSample> bad = s.samples;
  bad[1].cell = 2;
  EXPECT_THAT(error_of(bad, 2, {1}), HasSubstr("cell out of range"));
  bad = s.samples;
  bad[0].duration_s = 0;
  EXPECT_THAT(error_of(bad, 2, {1}), HasSubstr("positive"));
  bad = s.samples;
  bad[0].duration_s = std::nan("");
  EXPECT_THAT(error_of(bad, 2, {1}), HasSubstr("positive"));
  bad = s.samples;
  bad[2].motion = nullptr;
  EXPECT_THAT(error_of(bad, 2, {1}), HasSubstr("without its motion"));
  EXPECT_THAT(error_of(s.samples, 2, {-1}), HasSubstr("lambda"));
}

}  // namespace
}  // namespace motion
