// Gap filling (linear / cubic / edges / limits in seconds) and the rejection
// of trials whose required marker is missing entirely (report 4.1).
#include "core/mocap/preprocessing/gap_filling.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/mocap/dataset/synthetic_carry.h"

namespace motion {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One marker "M" at `rate` Hz, position (f(t), 2 f(t), -f(t)) for t = frame / rate.
template <typename F>
Trial one_marker(int64_t frames, double rate, F f) {
  Trial t = Trial::empty({"M"}, frames, rate);
  t.id = "one";
  for (int64_t i = 0; i < frames; ++i) {
    const double x = f(static_cast<double>(i) / rate);
    t.at(i, 0, 0) = x;
    t.at(i, 0, 1) = 2 * x;
    t.at(i, 0, 2) = -x;
  }
  return t;
}

void punch(Trial& t, int64_t marker, int64_t first, int64_t count) {
  for (int64_t f = first; f < first + count; ++f)
    for (int a = 0; a < 3; ++a) t.at(f, marker, a) = kNaN;
}

TEST(GapFillingTest, LinearFillIsExactOnLinearMotion) {
  const auto line = [](double t) { return 0.3 + 1.7 * t; };
  const Trial truth = one_marker(100, 100.0, line);
  for (GapMethod method : {GapMethod::kLinear, GapMethod::kCubic}) {
    Trial t = truth;
    punch(t, 0, 40, 10);
    GapFillOptions o;
    o.method = method;
    const GapFillReport r = fill_gaps(t, o);
    EXPECT_EQ(r.filled(), 10);
    EXPECT_EQ(r.unfilled(), 0);
    EXPECT_EQ(r.markers[0].gaps, 1);
    for (int64_t f = 0; f < 100; ++f)
      for (int a = 0; a < 3; ++a) EXPECT_NEAR(t.at(f, 0, a), truth.at(f, 0, a), 1e-12) << f;
  }
}

TEST(GapFillingTest, CubicFillIsExactOnCubicMotionAndLinearIsNot) {
  const auto cubic = [](double t) { return 0.1 + t - 2.0 * t * t + 1.5 * t * t * t; };
  const Trial truth = one_marker(120, 120.0, cubic);
  Trial c = truth, l = truth;
  punch(c, 0, 50, 20);
  punch(l, 0, 50, 20);
  GapFillOptions o;
  o.method = GapMethod::kCubic;
  fill_gaps(c, o);
  o.method = GapMethod::kLinear;
  fill_gaps(l, o);
  double linear_error = 0;
  for (int64_t f = 50; f < 70; ++f) {
    EXPECT_NEAR(c.at(f, 0, 0), truth.at(f, 0, 0), 1e-9) << f;
    linear_error = std::max(linear_error, std::abs(l.at(f, 0, 0) - truth.at(f, 0, 0)));
  }
  EXPECT_GT(linear_error, 1e-4);  // the chord misses the curve
}

TEST(GapFillingTest, CubicFallsBackWhenOuterNeighboursAreMissing) {
  // Gaps two frames apart: the sample between them is a support point of both,
  // but the second gap's outer neighbour a-1 is inside the first gap.
  const auto line = [](double t) { return 2.0 - t; };
  const Trial truth = one_marker(60, 60.0, line);
  Trial t = truth;
  punch(t, 0, 0, 1);   // leading gap of one frame
  punch(t, 0, 10, 3);  // interior
  punch(t, 0, 14, 2);  // interior, a - 1 = 12 is a gap
  punch(t, 0, 59, 1);  // trailing
  const GapFillReport r = fill_gaps(t);
  EXPECT_EQ(r.unfilled(), 0);
  for (int64_t f = 1; f < 59; ++f) EXPECT_NEAR(t.at(f, 0, 0), truth.at(f, 0, 0), 1e-12) << f;
  EXPECT_EQ(t.at(0, 0, 0), truth.at(1, 0, 0));    // held from frame 1
  EXPECT_EQ(t.at(59, 0, 0), truth.at(58, 0, 0));  // held from frame 58
}

TEST(GapFillingTest, MaxGapIsInSecondsAtEveryRate) {
  // A 0.15 s gap is filled with max_gap_s = 0.2 and left alone with 0.1, at 100 and 240 Hz.
  for (double rate : {100.0, 240.0}) {
    const Trial truth = one_marker(static_cast<int64_t>(rate * 2), rate, [](double t) { return t; });
    const auto len = static_cast<int64_t>(std::llround(0.15 * rate));
    for (double max_gap : {0.2, 0.1}) {
      Trial t = truth;
      punch(t, 0, static_cast<int64_t>(rate / 2), len);
      GapFillOptions o;
      o.max_gap_s = max_gap;
      const MarkerGapReport r = fill_marker_gaps(t, 0, o);
      EXPECT_EQ(r.missing, len);
      if (max_gap > 0.15) {
        EXPECT_EQ(r.filled, len) << rate;
        EXPECT_TRUE(t.present(static_cast<int64_t>(rate / 2), 0));
      } else {
        EXPECT_EQ(r.filled, 0) << rate;
        EXPECT_EQ(r.unfilled_gaps, 1);
        EXPECT_EQ(r.longest_unfilled_frames, len);
        EXPECT_FALSE(t.present(static_cast<int64_t>(rate / 2), 0));  // untouched, not partly filled
      }
    }
  }
}

TEST(GapFillingTest, EdgeGapsAreHeldUpToTheMaximum) {
  const Trial truth = one_marker(100, 100.0, [](double t) { return 1.0 + t; });
  Trial t = truth;
  punch(t, 0, 0, 5);    // 0.05 s leading
  punch(t, 0, 70, 30);  // 0.30 s trailing: longer than 0.2 s
  const MarkerGapReport r = fill_marker_gaps(t, 0);
  EXPECT_EQ(r.filled, 5);
  EXPECT_EQ(r.unfilled_gaps, 1);
  for (int64_t f = 0; f < 5; ++f) EXPECT_EQ(t.at(f, 0, 1), truth.at(5, 0, 1));
  for (int64_t f = 70; f < 100; ++f) EXPECT_FALSE(t.present(f, 0));

  Trial no_edges = truth;
  punch(no_edges, 0, 0, 5);
  GapFillOptions o;
  o.fill_edges = false;
  EXPECT_EQ(fill_marker_gaps(no_edges, 0, o).filled, 0);
  EXPECT_FALSE(no_edges.present(0, 0));
}

TEST(GapFillingTest, PartlyMissingSampleIsAGap) {
  const Trial truth = one_marker(50, 50.0, [](double t) { return 3.0 * t; });
  Trial t = truth;
  t.at(20, 0, 1) = kNaN;  // only y
  EXPECT_EQ(fill_gaps(t).filled(), 1);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(t.at(20, 0, a), truth.at(20, 0, a), 1e-12);
}

TEST(GapFillingTest, EntirelyMissingMarkerStaysMissing) {
  Trial t = Trial::empty({"A"}, 10, 100.0);
  const GapFillReport r = fill_gaps(t);
  EXPECT_EQ(r.filled(), 0);
  EXPECT_EQ(r.unfilled(), 10);
}

TEST(GapFillingTest, TrialWithoutC7IsRejectedWithItsId) {
  SyntheticCarryOptions o;
  o.id = "P07_S_heavy_facing_03";
  o.duration_s = 1.0;
  Trial t = make_synthetic_carry(o);
  EXPECT_NO_THROW(require_markers(t));
  punch(t, 4, 0, t.frames);  // C7
  try {
    require_markers(t);
    FAIL() << "expected RejectedTrial";
  } catch (const RejectedTrial& e) {
    EXPECT_EQ(e.trial_id(), "P07_S_heavy_facing_03");
    EXPECT_EQ(e.marker(), "C7");
    EXPECT_NE(std::string(e.what()).find("P07_S_heavy_facing_03"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("C7"), std::string::npos) << e.what();
  }
  // A single present sample is enough (short gaps are filled later).
  t.at(3, 4, 0) = 0.1;
  t.at(3, 4, 1) = 0.2;
  t.at(3, 4, 2) = 1.5;
  EXPECT_NO_THROW(require_markers(t));
}

TEST(GapFillingTest, TrialWithoutAColumnIsRejected) {
  Trial t = Trial::empty({"LFHD", "RFHD"}, 5, 100.0);
  t.id = "short";
  for (int64_t f = 0; f < 5; ++f)
    for (int m = 0; m < 2; ++m)
      for (int a = 0; a < 3; ++a) t.at(f, m, a) = 0.5;
  EXPECT_NO_THROW(require_markers(t, {"LFHD", "RFHD"}));
  EXPECT_THROW(require_markers(t, {"LFHD", "C7"}), RejectedTrial);
  EXPECT_THROW(require_markers(t), RejectedTrial);  // the canonical 16 by default
}

TEST(GapFillingTest, DropIncompleteTrialsReportsEachRejection) {
  SyntheticCarryOptions o;
  o.duration_s = 0.5;
  std::vector<Trial> trials;
  for (int i = 0; i < 4; ++i) {
    o.id = "T" + std::to_string(i);
    trials.push_back(make_synthetic_carry(o));
  }
  punch(trials[1], 4, 0, trials[1].frames);   // C7
  punch(trials[3], 15, 0, trials[3].frames);  // BOWL
  std::vector<Rejection> rejected;
  const std::vector<Trial> kept = drop_incomplete_trials(trials, canonical_marker_names(), &rejected);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_EQ(kept[0].id, "T0");
  EXPECT_EQ(kept[1].id, "T2");
  ASSERT_EQ(rejected.size(), 2u);
  EXPECT_EQ(rejected[0].trial_id, "T1");
  EXPECT_EQ(rejected[0].marker, "C7");
  EXPECT_EQ(rejected[1].trial_id, "T3");
  EXPECT_EQ(rejected[1].marker, "BOWL");
  // Only C7 required (the study's rule): T3 passes.
  EXPECT_EQ(drop_incomplete_trials(trials, {"C7"}).size(), 3u);
}

}  // namespace
}  // namespace motion
