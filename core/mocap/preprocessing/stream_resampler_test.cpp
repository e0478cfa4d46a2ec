// The stream resampler gives, chunk by chunk, the frames the whole sequence
// gives at once, and refuses times that do not increase across chunks.
#include "core/mocap/preprocessing/stream_resampler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/mocap/preprocessing/irregular_sampling.h"

namespace motion {
namespace {

// 2 points, `frames` samples at 30 Hz with jitter and a 0.4 s drop in the middle.
Trial jittered(int64_t frames, std::vector<double>& times) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> jitter(-0.004, 0.004);
  Trial t = Trial::empty({"A", "BOWL"}, frames, 30);
  double at = 1.0;
  for (int64_t f = 0; f < frames; ++f) {
    at += 1.0 / 30 + jitter(rng) + (f == frames / 2 ? 0.4 : 0.0);
    times.push_back(at);
    for (int c = 0; c < 6; ++c) t.positions[static_cast<std::size_t>(f * 6 + c)] = std::sin(at * (c + 1));
  }
  return t;
}

Trial frames_of(const Trial& t, int64_t first, int64_t count) {
  Trial s = Trial::empty(t.marker_names, count, t.frame_rate_hz);
  std::copy_n(t.positions.begin() + first * 6, count * 6, s.positions.begin());
  return s;
}

TEST(StreamResamplerTest, ChunksGiveTheWholeSequencesFrames) {
  std::vector<double> times;
  const Trial whole = jittered(100, times);
  const Trial expected = resample_to_nominal_rate(whole, times);
  StreamResampler r(whole.marker_names, 30);
  std::vector<double> got;
  for (int64_t first = 0; first < 100; first += 7) {
    const int64_t n = std::min<int64_t>(7, 100 - first);
    const std::vector<double> part(times.begin() + first, times.begin() + first + n);
    const Trial out = r.push(frames_of(whole, first, n), part, first);
    got.insert(got.end(), out.positions.begin(), out.positions.end());
  }
  ASSERT_EQ(got.size(), expected.positions.size());
  int gaps = 0;
  for (std::size_t i = 0; i < got.size(); ++i) {
    if (std::isnan(expected.positions[i])) {
      EXPECT_TRUE(std::isnan(got[i])) << i;
      ++gaps;
    } else {
      EXPECT_NEAR(got[i], expected.positions[i], 1e-12) << i;
    }
  }
  EXPECT_GT(gaps, 0);  // the 0.4 s drop
}

TEST(StreamResamplerTest, TimesMustIncreaseAcrossChunksAndJumpsAreBounded) {
  IrregularSamplingOptions options;
  options.max_frames = 1000;
  StreamResampler r({"A"}, 30, options);
  Trial one = Trial::empty({"A"}, 2, 30);
  EXPECT_EQ(r.push(one, {0.0, 0.1}).frames, 4);  // 0, 1/30, 2/30, 3/30
  try {
    r.push(one, {0.1, 0.2}, 2);
    FAIL() << "a time repeated across chunks was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "timestamps_s[2]: not after the previous chunk's last time (times must increase)");
  }
  EXPECT_THROW(r.push(one, {0.2, 1e6}), std::invalid_argument);  // 3e7 frames
  EXPECT_THROW(r.push(one, {0.2, std::nan("")}), std::invalid_argument);
  EXPECT_THROW(r.push(one, {0.2}), std::invalid_argument);
  EXPECT_EQ(r.push(one, {0.15, 0.2}).frames, 3);  // 4/30 .. 6/30: the refused pushes left nothing behind
  EXPECT_THROW(StreamResampler({"A"}, 0), std::invalid_argument);
}

}  // namespace
}  // namespace motion
