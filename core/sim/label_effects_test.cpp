// Cue names, switches and the spread of personal expressions: most people
// show an effect, some barely, a few the other way round.
#include "core/sim/label_effects.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "core/random/random.h"

namespace motion::sim {
namespace {

TEST(SimLabelEffectsTest, NamesRoundTripAndUnknownNamesAreListed) {
  for (Cue c : all_cues()) EXPECT_EQ(cue_from_name(cue_name(c)), c);
  EXPECT_EQ(cue_label(Cue::kWeightLoad), "weight");
  EXPECT_EQ(cue_label(Cue::kBalanceGaze), "balance");
  EXPECT_EQ(cue_label(Cue::kStrategyPosture), "strategy");
  try {
    cue_from_name("head-pitch");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("balance-gaze"), std::string::npos) << e.what();
  }
}

TEST(SimLabelEffectsTest, SwitchesTurnCuesOffAndNameThem) {
  CueSwitches s;
  EXPECT_EQ(s.disabled_names(), "");
  s.disable(Cue::kBalanceTilt);
  s.disable(Cue::kWeightTempo);
  EXPECT_EQ(s.disabled_names(), "weight-tempo,balance-tilt");
  RandomStream a(5);
  const CueExpression e = draw_cue_expression(a);
  RandomStream ra(6), rb(6);
  const TrialCues on = draw_trial_cues(e, CueSwitches{}, ra);
  const TrialCues off = draw_trial_cues(e, s, rb);
  EXPECT_EQ(off[Cue::kBalanceTilt], 0.0);
  EXPECT_EQ(off[Cue::kWeightTempo], 0.0);
  EXPECT_EQ(off[Cue::kBalanceGaze], on[Cue::kBalanceGaze]);  // the other cues are unchanged
  EXPECT_EQ(ra.next(), rb.next());                           // and so is the stream
}

TEST(SimLabelEffectsTest, PeopleDifferSomeBarelyAFewReversed) {
  RandomStream rng(2024);
  int reversed = 0, near_zero = 0, total = 0;
  double sum = 0;
  for (int p = 0; p < 2000; ++p) {
    const CueExpression e = draw_cue_expression(rng);
    for (double v : e.scale) {
      reversed += v < 0 ? 1 : 0;
      near_zero += std::abs(v) < 0.25 ? 1 : 0;
      sum += v;
      ++total;
    }
  }
  EXPECT_NEAR(sum / total, 0.9, 0.03);  // nine in ten around 1, one near 0
  EXPECT_GT(reversed, total / 50);      // a few reversed
  EXPECT_LT(reversed, total / 6);       // but most show the effect
  EXPECT_GT(near_zero, total / 30);     // some barely
}

}  // namespace
}  // namespace motion::sim
