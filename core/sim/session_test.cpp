// Sessions: the bridges are continuous and keep the bowl still, the carries
// listed are the trials' motion windows in the joined recording, the online
// detector finds them, and a simulated participant's session has their labels.
#include "core/sim/session.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/mocap/dataset/synthetic_carry.h"
#include "core/mocap/preprocessing/motion_window.h"
#include "core/mocap/preprocessing/online_carry_detector.h"

namespace motion::sim {
namespace {

std::vector<Trial> synthetic_trials(int count) {
  std::vector<Trial> trials;
  for (int i = 0; i < count; ++i) {
    SyntheticCarryOptions o;
    o.seed = static_cast<uint64_t>(10 + i);
    o.id = "carry" + std::to_string(i);
    o.move_end_s = 3.0 + 0.3 * i;
    trials.push_back(make_synthetic_carry(o));
  }
  return trials;
}

// The largest jump of any marker between two consecutive frames where it is present in both.
double largest_step_m(const Trial& t) {
  double largest = 0;
  for (int64_t f = 1; f < t.frames; ++f)
    for (int64_t m = 0; m < t.markers(); ++m) {
      if (!t.present(f, m) || !t.present(f - 1, m)) continue;
      double sq = 0;
      for (int a = 0; a < 3; ++a) sq += std::pow(t.at(f, m, a) - t.at(f - 1, m, a), 2);
      largest = std::max(largest, std::sqrt(sq));
    }
  return largest;
}

TEST(SessionTest, TheRecordingIsContinuousAcrossBridges) {
  const std::vector<Trial> trials = synthetic_trials(3);
  const Session s = join_trials(trials);
  int64_t frames = 0;
  for (const Trial& t : trials) frames += t.frames;
  EXPECT_GT(s.recording.frames, frames + 2 * std::llround(4.0 * 119.88));  // two bridges of >= 4.1 s
  // Walking (~1.5 m/s at most) moves a marker ~1.3 cm per frame; noise adds a few mm.
  EXPECT_LT(largest_step_m(s.recording), 0.03);
  // The separate trials jump at their joins (bowl back at its start): the bridge is what makes it continuous.
  Trial naive = trials[0];
  naive.frames += trials[1].frames;
  naive.positions.insert(naive.positions.end(), trials[1].positions.begin(), trials[1].positions.end());
  EXPECT_GT(largest_step_m(naive), 0.5);
}

TEST(SessionTest, TheCarriesAreTheTrialsMotionWindows) {
  const std::vector<Trial> trials = synthetic_trials(3);
  const Session s = join_trials(trials);
  ASSERT_EQ(s.carries.size(), 3u);
  int64_t previous_last = -1;
  for (std::size_t i = 0; i < 3; ++i) {
    const SessionCarry& c = s.carries[i];
    EXPECT_EQ(c.trial_id, trials[i].id);
    const MotionWindow w = motion_window(trials[i]);
    EXPECT_EQ(c.last_frame - c.first_frame, w.last_frame - w.first_frame);
    EXPECT_NEAR(c.start_s, static_cast<double>(c.first_frame) / 119.88, 1e-12);
    EXPECT_GT(c.first_frame, previous_last);
    previous_last = c.last_frame;
  }
  // The whole session has no other motion: the online detector finds exactly these carries.
  OnlineCarryDetector detector(s.recording.frame_rate_hz);
  std::vector<CarryEvent> finished;
  for (auto& e : detector.push(s.recording))
    if (e.kind == CarryEvent::Kind::kFinished) finished.push_back(e);
  for (auto& e : detector.finish())
    if (e.kind == CarryEvent::Kind::kFinished) finished.push_back(e);
  ASSERT_EQ(finished.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(static_cast<double>(finished[i].first_frame), static_cast<double>(s.carries[i].first_frame), 2.0);
    EXPECT_NEAR(static_cast<double>(finished[i].last_frame), static_cast<double>(s.carries[i].last_frame), 2.0);
  }
}

TEST(SessionTest, ASimulatedParticipantsSessionHasTheirTrialsAndLabels) {
  SimulatorConfig config;
  config.participants = 2;
  const CorpusPlan plan = plan_corpus(config);
  SessionOptions o;
  o.trials_per_session = 3;
  const Session s = simulate_session(plan, 1, o);
  EXPECT_EQ(s.recording.id, plan.participants[1].id + "_session");
  ASSERT_EQ(s.carries.size(), 3u);
  for (const SessionCarry& c : s.carries) {
    EXPECT_EQ(c.labels.participant, plan.participants[1].id);
    EXPECT_FALSE(c.labels.weight.empty());
    EXPECT_GT(c.end_s - c.start_s, 0.5);
  }
  EXPECT_LT(largest_step_m(s.recording), 0.06);
}

TEST(SessionTest, RefusesNoTrialsAndMixedRates) {
  EXPECT_THROW(join_trials({}), std::invalid_argument);
  std::vector<Trial> trials = synthetic_trials(2);
  trials[1].frame_rate_hz = 100;
  EXPECT_THROW(join_trials(trials), std::invalid_argument);
}

}  // namespace
}  // namespace motion::sim
