// Per-feature z-scoring from the training split (report 5.2): statistics,
// leakage, floor, apply / invert round trip and the metadata round trip.
#include "core/mocap/preprocessing/normalization.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace motion {
namespace {

std::vector<FeatureMatrix> random_samples(int count, int64_t rows, int64_t cols, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<FeatureMatrix> v;
  for (int s = 0; s < count; ++s) {
    FeatureMatrix x(rows, cols);
    for (int64_t r = 0; r < rows; ++r)
      for (int64_t c = 0; c < cols; ++c) x(r, c) = static_cast<float>(0.5 * c - 3.0 + (0.01 + 0.1 * c) * noise(rng));
    v.push_back(x);
  }
  return v;
}

TEST(NormalizationTest, StatisticsArePerFeatureOverAllTimeStepsOfTheTrainingSamples) {
  FeatureMatrix a(2, 2), b(1, 2);
  a << 1, 10, 3, 20;
  b << 5, 60;
  const FeatureNormalization n = FeatureNormalization::fit({a, b});
  ASSERT_EQ(n.features(), 2);
  EXPECT_DOUBLE_EQ(n.mean()[0], 3.0);
  EXPECT_DOUBLE_EQ(n.mean()[1], 30.0);
  EXPECT_DOUBLE_EQ(n.stddev()[0], std::sqrt(8.0 / 3.0));  // population std
  EXPECT_DOUBLE_EQ(n.stddev()[1], std::sqrt((400.0 + 100.0 + 900.0) / 3.0));
}

TEST(NormalizationTest, OnlyTrainingSamplesCount) {
  std::vector<FeatureMatrix> s = random_samples(10, 32, 48, 1);
  const std::vector<std::size_t> train = {0, 1, 2, 3, 4, 5, 6, 7};
  const FeatureNormalization ref = FeatureNormalization::fit(s, train);
  s[8].setConstant(1000.0f);  // validation samples change: statistics do not
  s[9].setConstant(-1000.0f);
  EXPECT_EQ(FeatureNormalization::fit(s, train), ref);
  EXPECT_NE(FeatureNormalization::fit(s), ref);
  EXPECT_THROW(FeatureNormalization::fit(s, {0, 10}), std::out_of_range);
  EXPECT_THROW(FeatureNormalization::fit(s, std::vector<std::size_t>{}), std::invalid_argument);
}

TEST(NormalizationTest, AppliedTrainingDataHasZeroMeanUnitStd) {
  std::vector<FeatureMatrix> s = random_samples(20, 32, 48, 2);
  const FeatureNormalization n = FeatureNormalization::fit(s);
  std::vector<double> sum(48, 0.0), sq(48, 0.0);
  for (auto& x : s) {
    n.apply(x);
    for (int64_t r = 0; r < x.rows(); ++r)
      for (int64_t c = 0; c < 48; ++c) {
        sum[static_cast<std::size_t>(c)] += x(r, c);
        sq[static_cast<std::size_t>(c)] += static_cast<double>(x(r, c)) * x(r, c);
      }
  }
  const double count = 20 * 32;
  for (std::size_t c = 0; c < 48; ++c) {
    EXPECT_NEAR(sum[c] / count, 0.0, 1e-5) << c;
    EXPECT_NEAR(sq[c] / count, 1.0, 1e-4) << c;
  }
}

TEST(NormalizationTest, InvertUndoesApply) {
  const std::vector<FeatureMatrix> s = random_samples(5, 32, 48, 3);
  const FeatureNormalization n = FeatureNormalization::fit(s, {0, 1, 2});
  for (const auto& x : s) {
    const FeatureMatrix z = n.applied(x);
    EXPECT_GT((z - x).cwiseAbs().maxCoeff(), 0.1f);
    EXPECT_LT((n.inverted(z) - x).cwiseAbs().maxCoeff(), 1e-5f);
  }
  FeatureMatrix wrong(3, 47);
  EXPECT_THROW(n.apply(wrong), std::invalid_argument);
}

TEST(NormalizationTest, ConstantFeatureUsesTheFloorAndNaNIsSkipped) {
  FeatureMatrix a(3, 2);
  a << 1, 2, 1, std::numeric_limits<float>::quiet_NaN(), 1, 4;
  const FeatureNormalization n = FeatureNormalization::fit({a}, 1e-3);
  EXPECT_EQ(n.stddev()[0], 1e-3);
  EXPECT_DOUBLE_EQ(n.mean()[1], 3.0);
  EXPECT_DOUBLE_EQ(n.stddev()[1], 1.0);
  FeatureMatrix z = n.applied(a);
  EXPECT_EQ(z(0, 0), 0.0f);
  EXPECT_TRUE(std::isnan(z(1, 1)));  // NaN stays NaN
  FeatureMatrix all_nan = FeatureMatrix::Constant(2, 2, std::numeric_limits<float>::quiet_NaN());
  EXPECT_THROW(FeatureNormalization::fit({all_nan}), std::invalid_argument);
}

TEST(NormalizationTest, MetadataRoundTripIsExact) {
  const FeatureNormalization n({0.1 + 0.2, -1.0 / 3.0, 1e-300, 12345.678901234567},
                               {std::sqrt(2.0), 1e-6, 7.0, 0.30000000000000004}, 1e-6);
  std::map<std::string, std::string> md = {{"model", "classifier"}};
  n.write_metadata(md);
  EXPECT_EQ(md.at("model"), "classifier");
  EXPECT_EQ(md.at("normalization.features"), "4");
  EXPECT_EQ(FeatureNormalization::from_metadata(md), n);
  // Under another prefix, next to the first.
  n.write_metadata(md, "critic.norm.");
  EXPECT_EQ(FeatureNormalization::from_metadata(md, "critic.norm."), n);

  const FeatureNormalization fitted = FeatureNormalization::fit(random_samples(3, 32, 48, 4));
  EXPECT_EQ(FeatureNormalization::from_metadata(fitted.to_metadata()), fitted);
}

TEST(NormalizationTest, MalformedMetadataNamesTheKey) {
  const std::map<std::string, std::string> good = FeatureNormalization({1, 2}, {3, 4}).to_metadata();
  auto expect_error = [](const std::map<std::string, std::string>& md, const std::string& key) {
    try {
      FeatureNormalization::from_metadata(md);
      ADD_FAILURE() << "expected an error for " << key;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  auto md = good;
  md.erase("normalization.std");
  expect_error(md, "normalization.std");
  md = good;
  md["normalization.mean"] = "1,2,3";
  expect_error(md, "normalization.mean");
  md = good;
  md["normalization.mean"] = "1,abc";
  expect_error(md, "normalization.mean");
  md = good;
  md["normalization.std"] = "1,0";  // zero std
  expect_error(md, "std");
  md = good;
  md["normalization.features"] = "2.5";
  expect_error(md, "normalization.features");
  EXPECT_THROW(FeatureNormalization({1}, {1, 2}), std::invalid_argument);
}

}  // namespace
}  // namespace motion
