// Spike removal: ghost samples and swaps become gaps, real motion (however
// fast a person moves) stays, a jump without a return stays, bad settings
// are refused.
#include "core/mocap/preprocessing/sample_spikes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace motion {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Two markers at 120 Hz: A moves along x at `speed` m/s, B 0.3 m beside it.
Trial two_markers(int64_t frames, double speed) {
  Trial t = Trial::empty({"A", "B"}, frames, 120.0);
  t.id = "spikes";
  for (int64_t f = 0; f < frames; ++f) {
    const double x = speed * static_cast<double>(f) / 120.0;
    t.at(f, 0, 0) = x;
    t.at(f, 0, 1) = 0.0;
    t.at(f, 0, 2) = 1.0;
    t.at(f, 1, 0) = x;
    t.at(f, 1, 1) = 0.3;
    t.at(f, 1, 2) = 1.0;
  }
  return t;
}

TEST(SampleSpikesTest, GhostSamplesBecomeGaps) {
  Trial t = two_markers(100, 1.0);
  for (int64_t f = 40; f < 43; ++f) t.at(f, 0, 2) += 0.2;  // 20 cm up for 3 frames
  const SpikeReport r = remove_spikes(t);
  EXPECT_EQ(r.spikes, 1);
  EXPECT_EQ(r.samples, 3);
  EXPECT_TRUE(t.present(39, 0));
  for (int64_t f = 40; f < 43; ++f) EXPECT_FALSE(t.present(f, 0)) << f;
  EXPECT_TRUE(t.present(43, 0));
  for (int64_t f = 0; f < 100; ++f) EXPECT_TRUE(t.present(f, 1));
}

TEST(SampleSpikesTest, SwappedMarkersAreBothRemoved) {
  Trial t = two_markers(100, 0.5);
  for (int64_t f = 60; f < 65; ++f)
    for (int a = 0; a < 3; ++a) std::swap(t.at(f, 0, a), t.at(f, 1, a));
  const SpikeReport r = remove_spikes(t);
  EXPECT_EQ(r.spikes, 2);
  EXPECT_EQ(r.samples, 10);
  for (int64_t f = 60; f < 65; ++f) {
    EXPECT_FALSE(t.present(f, 0));
    EXPECT_FALSE(t.present(f, 1));
  }
}

TEST(SampleSpikesTest, FastHumanMotionAndGapsAreKept) {
  Trial t = two_markers(120, 4.0);                         // faster than a hand in transport
  for (int64_t f = 30; f < 40; ++f) t.at(f, 0, 0) = kNaN;  // an occlusion across which it moved 33 cm
  const SpikeReport r = remove_spikes(t);
  EXPECT_EQ(r.spikes, 0);
  EXPECT_TRUE(t.present(40, 0));
}

TEST(SampleSpikesTest, AJumpWithoutReturnIsLeftAlone) {
  Trial t = two_markers(100, 0.0);
  for (int64_t f = 50; f < 100; ++f) t.at(f, 0, 0) += 0.5;  // relabelled for good: no return within 0.06 s
  const SpikeReport r = remove_spikes(t);
  EXPECT_EQ(r.spikes, 0);
  for (int64_t f = 0; f < 100; ++f) EXPECT_TRUE(t.present(f, 0));
}

TEST(SampleSpikesTest, LongerRunsThanTheLimitAreNotSpikes) {
  Trial t = two_markers(100, 0.0);
  for (int64_t f = 20; f < 40; ++f) t.at(f, 0, 1) += 0.3;  // 20 frames = 0.17 s
  EXPECT_EQ(remove_spikes(t).spikes, 0);
  SpikeOptions wide;
  wide.max_spike_s = 0.2;
  EXPECT_EQ(remove_spikes(t, wide).spikes, 1);
  SpikeOptions off;
  off.enabled = false;
  Trial u = two_markers(50, 0.0);
  u.at(10, 0, 0) += 1.0;
  EXPECT_EQ(remove_spikes(u, off).samples, 0);
  EXPECT_EQ(remove_spikes(u).samples, 1);
}

TEST(SampleSpikesTest, RefusesBadRatesAndLimits) {
  Trial t = two_markers(10, 0.0);
  SpikeOptions bad;
  bad.max_speed_mps = 0;
  EXPECT_THROW(remove_spikes(t, bad), std::invalid_argument);
  bad = SpikeOptions{};
  bad.max_spike_s = -1;
  EXPECT_THROW(remove_spikes(t, bad), std::invalid_argument);
  t.frame_rate_hz = 0;
  EXPECT_THROW(remove_spikes(t), std::invalid_argument);
}

}  // namespace
}  // namespace motion
