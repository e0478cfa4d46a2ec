// Irregular times to the nominal rate: jitter interpolated away, drops left as
// gaps, bad times refused naming the index, the frame limit checked first.
#include "core/mocap/preprocessing/irregular_sampling.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace motion {
namespace {

using ::testing::HasSubstr;

// One marker moving along x at 1 m/s, sampled at `times`.
Trial moving(const std::vector<double>& times, double rate) {
  Trial t = Trial::empty({"BOWL"}, static_cast<int64_t>(times.size()), rate);
  for (std::size_t i = 0; i < times.size(); ++i) {
    t.at(static_cast<int64_t>(i), 0, 0) = times[i];
    t.at(static_cast<int64_t>(i), 0, 1) = 0;
    t.at(static_cast<int64_t>(i), 0, 2) = 1;
  }
  return t;
}

TEST(IrregularSamplingTest, JitterIsInterpolatedAwayAndDropsAreGaps) {
  std::vector<double> times;
  for (int k = 0; k < 30; ++k) times.push_back(k / 30.0 + (k % 2 ? 0.004 : -0.003) + 10.0);
  times.erase(times.begin() + 12, times.begin() + 22);  // 10 dropped frames: 0.36 s without a sample
  const Trial out = resample_to_nominal_rate(moving(times, 30), times);
  EXPECT_EQ(out.frame_rate_hz, 30);
  EXPECT_EQ(out.frames, static_cast<int64_t>(std::floor((times.back() - times.front()) * 30)) + 1);
  for (int64_t k = 0; k < out.frames; ++k) {
    const double t = times.front() + static_cast<double>(k) / 30;
    if (t > times[11] && t < times[12]) {
      EXPECT_TRUE(std::isnan(out.at(k, 0, 0))) << k;
    } else {
      EXPECT_NEAR(out.at(k, 0, 0), t, 1e-9) << k;  // linear motion: interpolation is exact
    }
  }
}

TEST(IrregularSamplingTest, BadTimesAreRefusedNamingTheIndex) {
  const Trial t = moving({0, 0.1, 0.2}, 10);
  EXPECT_THAT(
      [&] {
        resample_to_nominal_rate(t, {0, 0.1});
      },
      testing::ThrowsMessage<std::invalid_argument>(HasSubstr("2 times for 3 frames")));
  EXPECT_THAT(
      [&] {
        resample_to_nominal_rate(t, {0, 0.1, 0.1});
      },
      testing::ThrowsMessage<std::invalid_argument>(HasSubstr("timestamps_s[2]: not after")));
  EXPECT_THAT(
      [&] {
        resample_to_nominal_rate(t, {0, NAN, 0.2});
      },
      testing::ThrowsMessage<std::invalid_argument>(HasSubstr("timestamps_s[1]: not finite")));
  IrregularSamplingOptions o;
  o.max_frames = 100;
  EXPECT_THAT(
      [&] {
        resample_to_nominal_rate(t, {0, 0.1, 1e12}, o);
      },
      testing::ThrowsMessage<std::invalid_argument>(HasSubstr("more than 100 frames")));
}

}  // namespace
}  // namespace motion
