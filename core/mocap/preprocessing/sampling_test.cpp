// Classification (every 12th frame at 119.88 Hz, 32 frames around the window
// centre, report 5.2) and synthesis (32 frames over the window, chapter 6)
// sampling: exact on linear motion, rate-independent, short windows.
#include "core/mocap/preprocessing/sampling.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/mocap/naming/markers.h"

namespace motion {
namespace {

// Canonical 16-marker trial whose marker m, axis a moves linearly:
// p(t) = base(m, a) + velocity(m, a) * t.
double base(int m, int a) { return 0.1 * m + 0.01 * a; }
double velocity(int m, int a) { return 0.05 * (m - 7) + 0.3 * (a - 1); }
Trial linear_trial(double rate, double duration_s) {
  const auto frames = static_cast<int64_t>(std::llround(duration_s * rate));
  Trial t = Trial::empty({kMarkerNames.begin(), kMarkerNames.end()}, frames, rate);
  t.id = "linear";
  t.labels.weight = "heavy";
  for (int64_t f = 0; f < frames; ++f)
    for (int m = 0; m < kMarkerCount; ++m)
      for (int a = 0; a < 3; ++a) t.at(f, m, a) = base(m, a) + velocity(m, a) * static_cast<double>(f) / rate;
  return t;
}

MotionWindow window_of(const Trial& t, double start_s, double end_s) {
  MotionWindow w;
  w.frame_rate_hz = t.frame_rate_hz;
  w.first_frame = static_cast<int64_t>(std::llround(start_s * t.frame_rate_hz));
  w.last_frame = static_cast<int64_t>(std::llround(end_s * t.frame_rate_hz));
  return w;
}

TEST(SamplingTest, ClassificationTimesAreCentredWithTheStudyStep) {
  MotionWindow w;
  w.frame_rate_hz = 119.88;
  w.first_frame = 100;
  w.last_frame = 700;
  const std::vector<double> t = classification_sample_times(w);
  ASSERT_EQ(t.size(), 32u);
  EXPECT_NEAR(kClassificationStepS, 0.1001, 1e-4);
  for (std::size_t i = 1; i < t.size(); ++i) EXPECT_NEAR(t[i] - t[i - 1], 12.0 / 119.88, 1e-12);
  EXPECT_NEAR(0.5 * (t.front() + t.back()), w.centre_s(), 1e-12);
  EXPECT_NEAR(t.back() - t.front(), 31 * 12.0 / 119.88, 1e-12);
}

TEST(SamplingTest, ClassificationAt119_88HzTakesEvery12thFrame) {
  const Trial t = linear_trial(119.88, 10.0);
  MotionWindow w = window_of(t, 1.0, 0);
  w.last_frame = w.first_frame + 600;  // centre on a whole frame
  const Trial s = sample_classification(t, w);
  ASSERT_EQ(s.frames, 32);
  EXPECT_NEAR(s.frame_rate_hz, 119.88 / 12, 1e-9);
  EXPECT_EQ(s.id, "linear");
  EXPECT_EQ(s.labels.weight, "heavy");
  const int64_t centre = (w.first_frame + w.last_frame) / 2;
  for (int64_t i = 0; i < 32; ++i) {
    const int64_t frame = centre - 186 + 12 * i;  // (i - 15.5) * 12 frames from the centre
    for (int m = 0; m < kMarkerCount; ++m)
      for (int a = 0; a < 3; ++a) EXPECT_NEAR(s.at(i, m, a), t.at(frame, m, a), 1e-12) << i;
  }
}

TEST(SamplingTest, LinearMotionIsSampledExactlyAtAnyRate) {
  for (double rate : {100.0, 119.88, 240.0, 57.3}) {
    const Trial t = linear_trial(rate, 8.0);
    const MotionWindow w = window_of(t, 1.5, 6.0);
    const std::vector<double> times = classification_sample_times(w);
    const Trial s = sample_classification(t, w);
    for (int64_t i = 0; i < 32; ++i)
      for (int m = 0; m < kMarkerCount; ++m)
        for (int a = 0; a < 3; ++a)
          EXPECT_NEAR(s.at(i, m, a), base(m, a) + velocity(m, a) * times[static_cast<std::size_t>(i)], 1e-12) << rate;
    const SynthesisSample y = sample_synthesis(t, w);
    ASSERT_EQ(y.sequence.frames, 32);
    EXPECT_NEAR(y.duration_s, w.duration_s(), 1e-12);
    for (int64_t i = 0; i < 32; ++i) {
      const double ti = w.start_s() + static_cast<double>(i) * w.duration_s() / 31;
      for (int m = 0; m < kMarkerCount; ++m)
        for (int a = 0; a < 3; ++a)
          EXPECT_NEAR(y.sequence.at(i, m, a), base(m, a) + velocity(m, a) * ti, 1e-12) << rate;
    }
  }
}

TEST(SamplingTest, SameMotionAtDifferentRatesGivesTheSameSequence) {
  const Trial a = linear_trial(119.88, 6.0);
  const Trial b = linear_trial(240.0, 6.0);
  const MotionWindow wa = window_of(a, 1.0, 3.5), wb = window_of(b, 1.0, 3.5);
  const FeatureMatrix xa = to_feature_matrix(sample_classification(a, wa));
  const FeatureMatrix xb = to_feature_matrix(sample_classification(b, wb));
  // Window boundaries round to the nearest frame at each rate (<= half a frame at 119.88 Hz).
  EXPECT_LT((xa - xb).cwiseAbs().maxCoeff(), 0.7 * 0.5 / 119.88 + 1e-6);  // max speed 0.7 m/s
}

TEST(SamplingTest, ShortWindowExtendsIntoStillPhasesAndHoldsTheEnds) {
  // 2.5 s trial, window 1.0-2.0 s: the 3.1 s of samples run from -0.05 s to 3.05 s.
  const Trial t = linear_trial(100.0, 2.5);
  const MotionWindow w = window_of(t, 1.0, 2.0);
  const std::vector<double> times = classification_sample_times(w);
  EXPECT_NEAR(times.front(), 1.5 - 15.5 * kClassificationStepS, 1e-12);
  EXPECT_LT(times.front(), 0.0);
  EXPECT_GT(times.back(), t.duration_s());
  const Trial s = sample_classification(t, w);
  const int64_t last = t.frames - 1;
  int before = 0, inside = 0, after = 0;
  for (std::size_t i = 0; i < times.size(); ++i) {
    const auto row = static_cast<int64_t>(i);
    if (times[i] < w.start_s()) ++before;
    if (times[i] > w.end_s()) ++after;
    if (times[i] >= w.start_s() && times[i] <= w.end_s()) ++inside;
    for (int m = 0; m < kMarkerCount; ++m) {
      if (times[i] <= 0) {
        EXPECT_EQ(s.at(row, m, 0), t.at(0, m, 0)) << "held first frame";
      }
      if (times[i] >= static_cast<double>(last) / t.frame_rate_hz) {
        EXPECT_EQ(s.at(row, m, 0), t.at(last, m, 0)) << "held last frame";
      }
    }
  }
  EXPECT_EQ(before, after);  // centred
  EXPECT_EQ(inside, 10);     // ~1 s of the window at ~0.1 s steps
  EXPECT_EQ(before + inside + after, 32);
}

TEST(SamplingTest, SynthesisSpansTheWholeWindow) {
  const Trial t = linear_trial(119.88, 5.0);
  const MotionWindow w = window_of(t, 0.8, 4.1);
  const std::vector<double> times = synthesis_sample_times(w);
  ASSERT_EQ(times.size(), 32u);
  EXPECT_EQ(times.front(), w.start_s());
  EXPECT_EQ(times.back(), w.end_s());
  const SynthesisSample y = sample_synthesis(t, w);
  EXPECT_NEAR(y.duration_s, (w.last_frame - w.first_frame) / 119.88, 1e-12);
  EXPECT_NEAR(y.sequence.frame_rate_hz, 31 / y.duration_s, 1e-9);
  for (int m = 0; m < kMarkerCount; ++m) {
    EXPECT_NEAR(y.sequence.at(0, m, 2), t.at(w.first_frame, m, 2), 1e-12);
    EXPECT_NEAR(y.sequence.at(31, m, 2), t.at(w.last_frame, m, 2), 1e-12);
  }
}

TEST(SamplingTest, GapsGiveNaNOnlyWhereTheyAreUsed) {
  Trial t = linear_trial(100.0, 2.0);
  for (int a = 0; a < 3; ++a) t.at(50, 4, a) = std::numeric_limits<double>::quiet_NaN();
  const Trial s = sample_at_times(t, {0.495, 0.5, 0.505, 0.515}, 100.0);
  EXPECT_TRUE(std::isnan(s.at(0, 4, 0)));   // between frames 49 and 50
  EXPECT_TRUE(std::isnan(s.at(1, 4, 0)));   // frame 50 itself
  EXPECT_TRUE(std::isnan(s.at(2, 4, 0)));   // between 50 and 51
  EXPECT_FALSE(std::isnan(s.at(3, 4, 0)));  // between 51 and 52
  EXPECT_FALSE(std::isnan(s.at(1, 5, 0)));  // other markers unaffected
}

TEST(SamplingTest, FeatureMatrixIsFrameByCanonicalColumns) {
  Trial t = linear_trial(100.0, 1.0);
  const MotionWindow w = window_of(t, 0.2, 0.8);
  const FeatureMatrix x = to_feature_matrix(sample_synthesis(t, w).sequence);
  ASSERT_EQ(x.rows(), 32);
  ASSERT_EQ(x.cols(), 48);
  EXPECT_TRUE(x.IsRowMajor);
  const Trial s = sample_synthesis(t, w).sequence;
  for (int m = 0; m < kMarkerCount; ++m)
    for (int a = 0; a < 3; ++a) EXPECT_EQ(x(5, 3 * m + a), static_cast<float>(s.at(5, m, a)));
  EXPECT_EQ(x.data()[48 * 5 + 3 * 15 + 2], x(5, 47));  // row-major storage

  // Columns are found by name: a trial with its markers in reverse order gives the same matrix.
  Trial reversed = Trial::empty({kMarkerNames.rbegin(), kMarkerNames.rend()}, s.frames, s.frame_rate_hz);
  for (int64_t f = 0; f < s.frames; ++f)
    for (int m = 0; m < kMarkerCount; ++m)
      for (int a = 0; a < 3; ++a) reversed.at(f, kMarkerCount - 1 - m, a) = s.at(f, m, a);
  EXPECT_EQ(to_feature_matrix(reversed), x);

  const Trial back = from_feature_matrix(x, 10.0, "gen");
  EXPECT_EQ(back.id, "gen");
  EXPECT_EQ(back.markers(), 16);
  EXPECT_EQ(to_feature_matrix(back), x);

  Trial partial = Trial::empty({"LFHD", "RFHD"}, 3, 100.0);
  EXPECT_THROW(to_feature_matrix(partial), std::invalid_argument);
}

TEST(SamplingTest, WindowOutsideTheTrialThrows) {
  const Trial t = linear_trial(100.0, 1.0);
  MotionWindow w = window_of(t, 0.2, 0.8);
  w.last_frame = t.frames;
  EXPECT_THROW(sample_classification(t, w), std::invalid_argument);
  w = window_of(t, 0.2, 0.8);
  w.frame_rate_hz = 50.0;
  EXPECT_THROW(sample_synthesis(t, w), std::invalid_argument);
}

}  // namespace
}  // namespace motion
