// Tracker sessions: the same seed gives the same session, the carries are the
// markers' session's, and the tracker's rate, times and errors are there.
#include "core/sim/tracker_session.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/mocap/naming/point_sets.h"
#include "core/mocap/preprocessing/irregular_sampling.h"
#include "core/mocap/preprocessing/online_carry_detector.h"

namespace motion::sim {
namespace {

CorpusPlan tracker_plan(PointSet set, const TrackerOptions& base = {}) {
  SimulatorConfig config;
  config.participants = 1;
  config.tracker = base;
  config.tracker.point_set = set;
  return plan_corpus(config);
}

SessionOptions three_trials() {
  SessionOptions o;
  o.trials_per_session = 3;
  return o;
}

int64_t dropped_frames(const Trial& t) {
  int64_t dropped = 0;
  for (int64_t f = 0; f < t.frames; ++f) {
    bool any = false;
    for (int64_t m = 0; m < t.markers(); ++m) any = any || t.present(f, m);
    dropped += any ? 0 : 1;
  }
  return dropped;
}

TEST(TrackerSessionTest, TheSameSeedGivesTheSameSession) {
  const CorpusPlan plan = tracker_plan(PointSet::kKinectV2);
  const Session a = simulate_session(plan, 0, three_trials());
  const Session b = simulate_session(plan, 0, three_trials());
  ASSERT_EQ(a.recording.frames, b.recording.frames);
  for (std::size_t i = 0; i < a.recording.positions.size(); ++i) {
    const double x = a.recording.positions[i], y = b.recording.positions[i];
    ASSERT_TRUE((std::isnan(x) && std::isnan(y)) || x == y) << i;
  }
  EXPECT_EQ(a.recording.timestamps_s, b.recording.timestamps_s);
  SessionOptions other = three_trials();
  other.seed = 2;
  EXPECT_NE(simulate_session(plan, 0, other).recording.timestamps_s, a.recording.timestamps_s);
}

TEST(TrackerSessionTest, TheCarriesAreTheMarkerSessionsAtTheTrackersRate) {
  for (const PointSet set : {PointSet::kKinectV2, PointSet::kMediaPipePose}) {
    const CorpusPlan plan = tracker_plan(set);
    CorpusPlan markers = plan;
    markers.config.tracker.point_set = PointSet::kMarkers;
    const Session tracked = simulate_session(plan, 0, three_trials());
    const Session marked = simulate_session(markers, 0, three_trials());
    ASSERT_EQ(tracked.carries.size(), marked.carries.size());
    ASSERT_EQ(tracked.carries.size(), 3u);
    for (std::size_t i = 0; i < tracked.carries.size(); ++i) {
      const SessionCarry &t = tracked.carries[i], &m = marked.carries[i];
      EXPECT_EQ(t.trial_id, m.trial_id);
      EXPECT_EQ(t.labels, m.labels);
      EXPECT_EQ(t.start_s, m.start_s);
      EXPECT_EQ(t.end_s, m.end_s);
      EXPECT_EQ(t.first_frame, std::llround(m.start_s * 30));
    }
    // The same length of recording, at 30 Hz.
    EXPECT_NEAR(tracked.recording.duration_s(), marked.recording.duration_s(), 0.1);
    EXPECT_EQ(tracked.recording.marker_names, point_set_names(set));
  }
}

TEST(TrackerSessionTest, TheTrackersErrorsAndTimesAreThere) {
  const Session s = simulate_session(tracker_plan(PointSet::kMediaPipePose), 0, three_trials());
  const Trial& t = s.recording;
  EXPECT_EQ(t.frame_rate_hz, 30);
  ASSERT_EQ(t.timestamps_s.size(), static_cast<std::size_t>(t.frames));
  double largest_jitter = 0;
  for (int64_t f = 0; f < t.frames; ++f) {
    if (f > 0) {
      ASSERT_GT(t.timestamps_s[f], t.timestamps_s[f - 1]);
    }
    largest_jitter = std::max(largest_jitter, std::abs(t.timestamps_s[f] - static_cast<double>(f) / 30));
  }
  EXPECT_GT(largest_jitter, 0.004);
  EXPECT_LT(largest_jitter, 0.03);
  const double drops = static_cast<double>(dropped_frames(t)) / static_cast<double>(t.frames);
  EXPECT_GT(drops, 0.02);
  EXPECT_LT(drops, 0.09);
  int64_t bowl_gaps = 0;
  for (int64_t f = 0; f < t.frames; ++f) bowl_gaps += t.present(f, t.markers() - 1) ? 0 : 1;
  EXPECT_GT(bowl_gaps, dropped_frames(t));  // the detector misses the bowl on frames with a body too
}

TEST(TrackerSessionTest, WithoutErrorsTheJointsAreContinuousAtNominalTimes) {
  TrackerOptions exact;
  exact.noise_m = exact.bowl_noise_m = exact.jitter_s = 0;
  exact.drop_fraction = exact.bowl_drop_fraction = exact.swap_rate_hz = exact.lost_limb_rate_hz = 0;
  const Session s = simulate_session(tracker_plan(PointSet::kKinectV2, exact), 0, three_trials());
  const Trial& t = s.recording;
  double largest = 0;
  for (int64_t f = 1; f < t.frames; ++f) {
    EXPECT_NEAR(t.timestamps_s[f], static_cast<double>(f) / 30, 1e-9);
    for (int64_t m = 0; m < t.markers(); ++m) {
      ASSERT_TRUE(t.present(f, m));
      double sq = 0;
      for (int a = 0; a < 3; ++a) sq += std::pow(t.at(f, m, a) - t.at(f - 1, m, a), 2);
      largest = std::max(largest, std::sqrt(sq));
    }
  }
  EXPECT_LT(largest, 0.15);  // a hand at up to ~4 m/s moves 13 cm in a 30 Hz frame; no jumps at the bridges
}

// The finished carries the online detector finds in a tracker session's virtual markers.
std::vector<CarryEvent> detected(const Trial& recording, PointSet set, const MotionWindowOptions& window) {
  const Trial nominal = resample_to_nominal_rate(recording, recording.timestamps_s);
  OnlineCarryOptions o;
  o.window = window;
  o.estimate_interval_s = 60;
  OnlineCarryDetector detector(nominal.frame_rate_hz, o);
  std::vector<CarryEvent> finished;
  for (std::vector<CarryEvent> events : {detector.push(canonical_from_joints(nominal, set)), detector.finish()})
    for (CarryEvent& e : events)
      if (e.kind == CarryEvent::Kind::kFinished) finished.push_back(std::move(e));
  return finished;
}

TEST(TrackerSessionTest, TheDetectedBowlWindowFindsEveryCarryAndTheMarkersWindowDoesNot) {
  SessionOptions o;
  o.trials_per_session = 8;
  for (const PointSet set : {PointSet::kKinectV2, PointSet::kMediaPipePose}) {
    const Session s = simulate_session(tracker_plan(set), 0, o);
    const std::vector<CarryEvent> found = detected(s.recording, set, detected_bowl_window({}));
    ASSERT_EQ(found.size(), s.carries.size());
    for (std::size_t i = 0; i < found.size(); ++i) {
      EXPECT_NEAR(static_cast<double>(found[i].first_frame) / 30, s.carries[i].start_s, 0.5);
      EXPECT_NEAR(static_cast<double>(found[i].last_frame) / 30, s.carries[i].end_s, 0.5);
    }
    // With the markers' 0.1 s filter the detector's noise reads as motion: the carries run together.
    EXPECT_LT(detected(s.recording, set, {}).size(), s.carries.size() / 2);
  }
}

TEST(TrackerSessionTest, RefusesTheMarkersSet) {
  EXPECT_THROW(simulate_tracker_session(tracker_plan(PointSet::kMarkers), 0, three_trials()), std::invalid_argument);
}

}  // namespace
}  // namespace motion::sim
