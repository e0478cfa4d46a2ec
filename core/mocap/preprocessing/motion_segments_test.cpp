// The shared motion-segment rules: hysteresis runs, the merge gap and the
// minimum duration in frames at the trial's rate, and the speed filter.
#include "core/mocap/preprocessing/motion_segments.h"

#include <gtest/gtest.h>

#include <vector>

namespace motion {
namespace {

TEST(MotionSegmentsTest, HysteresisKeepsRunsThatReachTheStartSpeed) {
  MotionWindowOptions o;  // start 0.15, stop 0.05
  HysteresisSegmenter h(o);
  const std::vector<double> speeds = {0, 0.06, 0.2, 0.1, 0.01, 0.06, 0.1, 0.02, 0.3, 0.3};
  std::vector<MotionSegment> found;
  for (double v : speeds)
    if (auto s = h.feed(v)) found.push_back(*s);
  ASSERT_EQ(found.size(), 1u);  // the second run never reaches 0.15
  EXPECT_EQ(found[0].first, 1);
  EXPECT_EQ(found[0].last, 3);
  EXPECT_TRUE(h.in_run());
  EXPECT_TRUE(h.run_confirmed());
  const auto last = h.flush();
  ASSERT_TRUE(last);
  EXPECT_EQ(last->first, 8);
  EXPECT_EQ(last->last, 9);
  EXPECT_DOUBLE_EQ(h.peak_speed(), 0.3);
}

TEST(MotionSegmentsTest, MergeGapAndMinimumDurationInSeconds) {
  MotionWindowOptions o;  // merge 0.5 s, minimum 0.3 s
  EXPECT_TRUE(within_merge_gap(100, 150, 100.0, o));
  EXPECT_FALSE(within_merge_gap(100, 151, 100.0, o));
  EXPECT_TRUE(long_enough({10, 40}, 100.0, o));
  EXPECT_FALSE(long_enough({10, 39}, 100.0, o));
  o.stop_speed_mps = 0.2;
  EXPECT_THROW(check_speed_thresholds(o), std::invalid_argument);
}

TEST(MotionSegmentsTest, FilteredSpeedOfAConstantVelocity) {
  const SpeedFilter filter = speed_filter({}, 100.0);
  EXPECT_EQ(filter.smoothing_half, 5);
  EXPECT_EQ(filter.derivative_half, 5);
  const auto position = [](int64_t f) { return std::array<double, 3>{0.01 * static_cast<double>(f), 0, 0}; };
  EXPECT_NEAR(filtered_speed(position, 50, 100, filter), 1.0, 1e-12);  // 1 cm per frame at 100 Hz
  EXPECT_EQ(filtered_speed(position, 0, 1, filter), 0.0);              // a single frame
}

}  // namespace
}  // namespace motion
