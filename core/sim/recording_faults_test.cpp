// Recording faults: gaps cluster on the hands and the bowl at grasp and
// release, a few are long; swaps and ghosts are rendered and the data
// layer's spike step removes them.
#include "core/sim/recording_faults.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/mocap/preprocessing/sample_spikes.h"
#include "core/sim/corpus.h"
#include "core/sim/trial_simulator.h"

namespace motion::sim {
namespace {

constexpr int kLeftHand = 11, kRightHand = 12, kBowl = 15;

TEST(SimRecordingFaultsTest, GapsClusterOnHandsAndBowlAtGraspAndRelease) {
  const CorpusPlan plan = plan_corpus(SimulatorConfig{});
  int near_events = 0, on_hands_or_bowl = 0, gaps = 0, glitches = 0, trials = 0;
  for (std::size_t i = 0; i < plan.trials.size(); i += 2, ++trials) {
    const TrialCondition& c = plan.trials[i];
    RandomStream rng(c.seed);
    const TrialPlan p = plan_trial(plan.participant_of(c), c, rng);
    glitches += p.glitches.empty() ? 0 : 1;
    for (const MarkerGap& g : p.gaps) {
      ++gaps;
      const bool hand_or_bowl = g.marker == kLeftHand || g.marker == kRightHand || g.marker == kBowl;
      on_hands_or_bowl += hand_or_bowl ? 1 : 0;
      const double mid = (static_cast<double>(g.first_frame) + 0.5 * static_cast<double>(g.frames)) / p.rate_hz;
      for (const HandPlan& h : p.hands) {
        if (h.used && (std::abs(mid - h.contact) < 0.4 || std::abs(mid - h.release) < 0.4)) {
          ++near_events;
          break;
        }
      }
    }
  }
  EXPECT_GT(on_hands_or_bowl, gaps / 2);
  EXPECT_GT(near_events, gaps / 2);
  EXPECT_GT(glitches, trials / 100);
  EXPECT_LT(glitches, trials / 10);
}

TEST(SimRecordingFaultsTest, SwapsAndGhostsAreRenderedAndRemovedAsSpikes) {
  const CorpusPlan plan = plan_corpus(SimulatorConfig{});
  const TrialCondition& c = plan.trials[7];
  RandomStream rng(c.seed);
  TrialPlan p = plan_trial(plan.participant_of(c), c, rng);
  p.gaps.clear();
  p.glitches.clear();
  const Trial clean = render_trial(plan.participant_of(c), c, p, 0.001);
  MarkerGlitch swap;
  swap.kind = MarkerGlitch::Kind::kSwap;
  swap.marker = kLeftHand;
  swap.other = kRightHand;
  swap.first_frame = 50;
  swap.frames = 4;
  MarkerGlitch ghost;
  ghost.marker = 0;
  ghost.first_frame = 120;
  ghost.frames = 2;
  ghost.offset = Eigen::Vector3d(0.0, 0.15, 0.0);
  p.glitches = {swap, ghost};
  Trial faulty = render_trial(plan.participant_of(c), c, p, 0.001);
  EXPECT_DOUBLE_EQ(faulty.at(51, kLeftHand, 0), clean.at(51, kRightHand, 0));
  EXPECT_NEAR(faulty.at(120, 0, 1) - clean.at(120, 0, 1), 0.15, 1e-12);
  const SpikeReport r = remove_spikes(faulty);
  EXPECT_EQ(r.spikes, 3);
  EXPECT_EQ(r.samples, 10);
  EXPECT_FALSE(faulty.present(52, kRightHand));
  EXPECT_FALSE(faulty.present(121, 0));
  EXPECT_TRUE(faulty.present(122, 0));
  // The clean trial has none: the body moves slower than the limit.
  Trial again = clean;
  EXPECT_EQ(remove_spikes(again).spikes, 0);
}

}  // namespace
}  // namespace motion::sim
