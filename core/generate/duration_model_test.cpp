// The duration model: a log-normal per condition cell, the pooled fit for a
// sparse cell, the observed range as its clamp, and its metadata round trip.
#include "core/generate/duration_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

namespace motion {
namespace {

TEST(DurationModelTest, PerCellLogNormalWithPooledFallback) {
  const DurationModel m = DurationModel::fit({0, 0, 1}, {2.0, 8.0, 3.0}, 3);
  EXPECT_NEAR(m.median_s(0), 4.0, 1e-12);  // exp(mean(log 2, log 8))
  EXPECT_NEAR(m.median_s(1), std::exp((std::log(2.0) + std::log(8.0) + std::log(3.0)) / 3), 1e-12);
  EXPECT_DOUBLE_EQ(m.sample(0, 100.0), 8.0);  // clamped to the observed range
  std::map<std::string, std::string> meta;
  m.write_metadata(meta);
  EXPECT_EQ(DurationModel::from_metadata(meta), m);
}

}  // namespace
}  // namespace motion
