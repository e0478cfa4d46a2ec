// Annotation: brief hand parts make a trial look like a neighbouring
// strategy; random and ambiguity-driven label errors at their rates; the
// corpus' labels differ from the performed strategies in a minority.
#include "core/sim/annotation.h"

#include <gtest/gtest.h>

#include "core/sim/corpus.h"

namespace motion::sim {
namespace {

// A plan with a 2 s transport (lift-off at 1 s, placed at 3 s).
TrialPlan transport_plan() {
  TrialPlan p;
  p.lift_start = 1.0;
  p.place_end = 3.0;
  return p;
}

void hold(TrialPlan& p, std::size_t hand, double contact, double release, bool steadying = false) {
  p.hands[hand].used = true;
  p.hands[hand].contact = contact;
  p.hands[hand].release = release;
  p.hands[hand].steadying = steadying;
}

TEST(SimAnnotationTest, BriefHandPartsMakeTrialsLookLikeANeighbour) {
  TrialPlan b = transport_plan();
  hold(b, 1, 0.5, 3.2);
  EXPECT_EQ(apparent_strategy(b, Strategy::kB), Strategy::kB);
  hold(b, 0, 1.8, 2.6, true);  // a steadying touch over 40 % of the transport
  EXPECT_EQ(apparent_strategy(b, Strategy::kB), Strategy::kG);

  TrialPlan g = transport_plan();
  hold(g, 1, 0.5, 3.2);
  hold(g, 0, 2.0, 2.3);  // the helping hand for 15 %
  EXPECT_EQ(apparent_strategy(g, Strategy::kG), Strategy::kB);
  hold(g, 0, 1.2, 2.9);
  EXPECT_EQ(apparent_strategy(g, Strategy::kG), Strategy::kG);

  TrialPlan d = transport_plan();  // right to left, handed over late
  hold(d, 1, 0.5, 2.7);
  hold(d, 0, 2.6, 3.2);
  EXPECT_EQ(apparent_strategy(d, Strategy::kD), Strategy::kB);
  hold(d, 0, 1.8, 3.2);
  hold(d, 1, 0.5, 2.0);
  EXPECT_EQ(apparent_strategy(d, Strategy::kD), Strategy::kD);
}

TEST(SimAnnotationTest, RatesOfRandomAndAmbiguousErrors) {
  TrialPlan g = transport_plan();
  hold(g, 1, 0.5, 3.2);
  hold(g, 0, 2.0, 2.3);
  PlanOptions options;
  options.label_noise = 0.0;
  options.ambiguous_label_rate = 0.3;
  RandomStream rng(1);
  int as_b = 0, n = 20000;
  for (int i = 0; i < n; ++i) as_b += annotate_strategy(g, Strategy::kG, options, rng) == Strategy::kB ? 1 : 0;
  EXPECT_NEAR(as_b / static_cast<double>(n), 0.3, 0.015);

  TrialPlan clear = transport_plan();
  hold(clear, 0, 0.5, 3.2);
  hold(clear, 1, 0.5, 3.2);
  options.label_noise = 0.1;
  int wrong = 0;
  for (int i = 0; i < n; ++i) {
    const Strategy s = annotate_strategy(clear, Strategy::kG, options, rng);
    if (s == Strategy::kG) continue;
    ++wrong;
    EXPECT_TRUE(s == Strategy::kE || s == Strategy::kF || s == Strategy::kH || s == Strategy::kI);
  }
  EXPECT_NEAR(wrong / static_cast<double>(n), 0.1, 0.01);
  options.label_noise = 0.0;
  options.ambiguous_label_rate = 0.0;
  for (int i = 0; i < 100; ++i) EXPECT_EQ(annotate_strategy(g, Strategy::kG, options, rng), Strategy::kG);
}

TEST(SimAnnotationTest, TheCorpusLabelsAMinorityDifferently) {
  const CorpusPlan plan = plan_corpus(SimulatorConfig{});
  int differ = 0, total = 0;
  for (std::size_t i = 0; i < plan.trials.size(); i += 2) {
    const TrialCondition& c = plan.trials[i];
    RandomStream rng(c.seed);
    const TrialPlan p = plan_trial(plan.participant_of(c), c, rng);
    differ += p.annotated_strategy != c.strategy ? 1 : 0;
    ++total;
  }
  // About 5 % at random plus about half of the ambiguous trials (docs/data.md).
  EXPECT_GT(differ, total / 12);
  EXPECT_LT(differ, total / 3);
}

}  // namespace
}  // namespace motion::sim
