// The motion window from the bowl's speed (report 5.2) on synthetic carries
// with a known motion (1.0 s to 3.5 s), noise, gaps and glitches, at several
// frame rates.
#include "core/mocap/preprocessing/motion_window.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/mocap/dataset/synthetic_carry.h"

namespace motion {
namespace {

constexpr int kBowl = 15;

void punch_seconds(Trial& t, int marker, double from_s, double length_s) {
  const auto first = static_cast<int64_t>(std::llround(from_s * t.frame_rate_hz));
  const auto count = static_cast<int64_t>(std::llround(length_s * t.frame_rate_hz));
  for (int64_t f = first; f < first + count; ++f)
    for (int a = 0; a < 3; ++a) t.at(f, marker, a) = std::numeric_limits<double>::quiet_NaN();
}

Trial carry(double rate, uint64_t seed) {
  SyntheticCarryOptions o;
  o.id = "carry";
  o.rate_hz = rate;
  o.seed = seed;
  Trial t = make_synthetic_carry(o);
  punch_seconds(t, kBowl, 0.4, 0.08);  // while still
  punch_seconds(t, kBowl, 2.0, 0.10);  // while moving fast
  punch_seconds(t, kBowl, 3.3, 0.05);  // while slowing down
  return t;
}

TEST(MotionWindowTest, FindsTheCarryWithNoiseAndGaps) {
  const Trial t = carry(119.88, 3);
  const MotionWindow w = motion_window(t);
  // The minimum-jerk carry passes 0.05 m/s about 0.14 s after it starts and before it ends.
  EXPECT_NEAR(w.start_s(), 1.0, 0.2);
  EXPECT_NEAR(w.end_s(), 3.5, 0.2);
  EXPECT_GT(w.start_s(), 1.0);
  EXPECT_LT(w.end_s(), 3.5);
  EXPECT_EQ(w.frame_rate_hz, 119.88);
  EXPECT_EQ(w.frames(), w.last_frame - w.first_frame + 1);
  EXPECT_GT(w.peak_speed_mps, 0.8);  // ~1.875 * 1.55 m / 2.5 s
  EXPECT_LT(w.peak_speed_mps, 1.4);
}

TEST(MotionWindowTest, SameWindowInSecondsAt100And119_88And240Hz) {
  const MotionWindow ref = motion_window(carry(119.88, 11));
  for (double rate : {100.0, 240.0}) {
    const MotionWindow w = motion_window(carry(rate, 17));
    EXPECT_NEAR(w.start_s(), ref.start_s(), 0.03) << rate;
    EXPECT_NEAR(w.end_s(), ref.end_s(), 0.03) << rate;
    EXPECT_EQ(w.frame_rate_hz, rate);
  }
}

TEST(MotionWindowTest, StillBowlSpeedStaysFarBelowTheStopThreshold) {
  SyntheticCarryOptions o;
  o.move_start_s = 10;  // never within the trial
  o.move_end_s = 12;
  const Trial t = make_synthetic_carry(o);
  const std::vector<double> v = smoothed_speed(t, kBowl);
  ASSERT_EQ(static_cast<int64_t>(v.size()), t.frames);
  for (double s : v) EXPECT_LT(s, MotionWindowOptions{}.stop_speed_mps / 2);
}

TEST(MotionWindowTest, BowlThatNeverMovesGivesNoWindow) {
  SyntheticCarryOptions o;
  o.id = "still_trial";
  o.move_start_s = 10;
  o.move_end_s = 12;
  const Trial t = make_synthetic_carry(o);
  std::string why;
  EXPECT_FALSE(find_motion_window(t, {}, &why).has_value());
  EXPECT_NE(why.find("never moves"), std::string::npos) << why;
  try {
    motion_window(t);
    FAIL() << "expected NoMotionError";
  } catch (const NoMotionError& e) {
    EXPECT_EQ(e.trial_id(), "still_trial");
    EXPECT_NE(std::string(e.what()).find("still_trial"), std::string::npos);
  }
}

TEST(MotionWindowTest, MissingBowlGivesNoWindow) {
  Trial t = carry(119.88, 1);
  punch_seconds(t, kBowl, 0, t.duration_s());
  std::string why;
  EXPECT_FALSE(find_motion_window(t, {}, &why));
  EXPECT_NE(why.find("missing entirely"), std::string::npos) << why;
  Trial no_column = Trial::empty({"LFHD"}, 10, 100.0);
  EXPECT_FALSE(find_motion_window(no_column, {}, &why));
  EXPECT_NE(why.find("no BOWL"), std::string::npos) << why;
}

TEST(MotionWindowTest, OneFrameGlitchDoesNotStartTheMotion) {
  Trial t = carry(119.88, 5);
  const MotionWindow clean = motion_window(t);
  const auto f = static_cast<int64_t>(0.2 * t.frame_rate_hz);
  t.at(f, kBowl, 0) += 0.3;  // a 30 cm marker swap for one frame
  // The glitch alone does exceed the start threshold near it...
  const std::vector<double> v = smoothed_speed(t, kBowl);
  double peak = 0;
  for (int64_t g = f - 20; g <= f + 20; ++g) peak = std::max(peak, v[static_cast<std::size_t>(g)]);
  EXPECT_GT(peak, MotionWindowOptions{}.start_speed_mps);
  // ...but is too short to count as a motion.
  const MotionWindow w = motion_window(t);
  EXPECT_EQ(w.first_frame, clean.first_frame);
  EXPECT_EQ(w.last_frame, clean.last_frame);
}

TEST(MotionWindowTest, ShortMotionIsRejectedByMinimumDuration) {
  SyntheticCarryOptions o;
  o.move_start_s = 1.0;
  o.move_end_s = 1.15;
  o.bowl_end = o.bowl_start + Eigen::Vector3d(0.06, 0, 0);
  o.lift_m = 0;
  const Trial t = make_synthetic_carry(o);
  MotionWindowOptions opts;
  std::string why;
  EXPECT_FALSE(find_motion_window(t, opts, &why)) << "a 0.15 s nudge is not a carry";
  EXPECT_NE(why.find("moves for at most"), std::string::npos) << why;
  opts.min_duration_s = 0.1;
  EXPECT_TRUE(find_motion_window(t, opts));
}

TEST(MotionWindowTest, PauseShorterThanMergeGapKeepsOneWindow) {
  // Two carries with a 0.3 s standstill between them: one window with the
  // default merge gap, the longer part alone without merging.
  SyntheticCarryOptions a;
  a.move_start_s = 1.0;
  a.move_end_s = 2.0;
  a.bowl_end = Eigen::Vector3d(1.1, 0, 0.75);
  const Trial first = make_synthetic_carry(a);
  SyntheticCarryOptions b = a;
  b.move_start_s = 2.3;
  b.move_end_s = 3.8;
  b.bowl_start = a.bowl_end;
  b.bowl_end = Eigen::Vector3d(2.1, 0.4, 0.75);
  Trial t = make_synthetic_carry(b);
  for (int64_t f = 0; f < t.frames; ++f)
    if (static_cast<double>(f) / t.frame_rate_hz < 2.15)
      for (int m = 0; m < t.markers(); ++m)
        for (int ax = 0; ax < 3; ++ax) t.at(f, m, ax) = first.at(f, m, ax);
  const MotionWindow merged = motion_window(t);
  EXPECT_NEAR(merged.start_s(), 1.0, 0.2);
  EXPECT_NEAR(merged.end_s(), 3.8, 0.2);
  MotionWindowOptions no_merge;
  no_merge.merge_gap_s = 0;
  const MotionWindow longest = motion_window(t, no_merge);
  EXPECT_NEAR(longest.start_s(), 2.3, 0.2);
  EXPECT_NEAR(longest.end_s(), 3.8, 0.2);
}

TEST(MotionWindowTest, InvalidThresholdsThrow) {
  MotionWindowOptions o;
  o.start_speed_mps = 0.01;  // below stop
  EXPECT_THROW(find_motion_window(carry(100.0, 1), o), std::invalid_argument);
}

// A rate of 1.8e20 Hz (or more) turned seconds into more frames than int64 holds
// (undefined behaviour; UBSan aborted). Now every conversion saturates and the answer is clean.
TEST(MotionWindowTest, AbsurdFrameRatesGiveACleanAnswer) {
  for (const double rate : {1.8e20, 1e30, 1e300}) {
    Trial t = make_synthetic_carry();
    t.frame_rate_hz = rate;
    std::string why;
    const std::optional<MotionWindow> w = find_motion_window(t, {}, &why);
    EXPECT_FALSE(w.has_value()) << rate;  // at such a rate the carry lasts no time at all
    EXPECT_FALSE(why.empty()) << rate;
  }
}

}  // namespace
}  // namespace motion
