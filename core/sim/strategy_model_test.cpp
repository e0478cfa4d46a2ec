// The strategy model: grips per strategy, the direction of every feature
// effect, calibration, and the tuned intercepts reproducing Table 4.1.
#include "core/sim/strategy_model.h"

#include <gtest/gtest.h>

#include <cmath>

namespace motion::sim {
namespace {

double share(const StrategyVector& p, std::initializer_list<Strategy> ss) {
  double s = 0;
  for (Strategy x : ss) s += p[static_cast<std::size_t>(x)];
  return s;
}

TrialCondition condition(int size, int weight, bool balanced, Orientation o) {
  TrialCondition c;
  c.size = size;
  c.weight = weight;
  c.balanced = balanced;
  c.orientation = o;
  return c;
}

TEST(SimStrategyTest, GripPlansAndLabels) {
  EXPECT_EQ(grip_plan(Strategy::kA).first, (Grip{true, false}));
  EXPECT_FALSE(grip_plan(Strategy::kA).changes());
  EXPECT_EQ(grip_plan(Strategy::kC).second, (Grip{false, true}));
  EXPECT_TRUE(grip_plan(Strategy::kC).joins_mid_carry());
  EXPECT_TRUE(grip_plan(Strategy::kC).releases_mid_carry());
  EXPECT_TRUE(grip_plan(Strategy::kE).joins_mid_carry());
  EXPECT_FALSE(grip_plan(Strategy::kE).releases_mid_carry());
  EXPECT_TRUE(grip_plan(Strategy::kH).releases_mid_carry());
  EXPECT_TRUE(grip_plan(Strategy::kG).first.bimanual());
  EXPECT_EQ(grip_plan(Strategy::kI).second, (Grip{true, false}));
  for (Strategy s : all_strategies()) EXPECT_EQ(strategy_from_label(strategy_label(s)), s);
  EXPECT_THROW(strategy_from_label("J"), std::invalid_argument);
}

TEST(SimStrategyModelTest, FeatureEffectsPointTheRightWay) {
  const StrategyModel model = default_strategy_model();
  Participant right;  // neutral preferences
  Participant left = right;
  left.dominant_hand = Hand::kLeft;
  const auto bimanual = {Strategy::kE, Strategy::kF, Strategy::kG, Strategy::kH, Strategy::kI};
  const auto handoff = {Strategy::kC, Strategy::kD};
  const auto left_first = {Strategy::kA, Strategy::kC, Strategy::kE};

  auto p = [&](const Participant& who, const TrialCondition& c) { return strategy_probabilities(model, who, c); };
  const TrialCondition base = condition(1, 1, false, Orientation::kFacing);
  double sum = 0;
  for (double v : p(right, base)) sum += v;
  EXPECT_NEAR(sum, 1.0, 1e-12);
  // Size: S < M < L < XL in bimanual share.
  double previous = 0;
  for (int size = 0; size < 4; ++size) {
    const double b = share(p(right, condition(size, 1, false, Orientation::kFacing)), bimanual);
    EXPECT_GT(b, previous) << size;
    previous = b;
  }
  // Weight: heavier objects are carried with two hands more often.
  EXPECT_GT(share(p(right, condition(1, 2, false, Orientation::kFacing)), bimanual),
            share(p(right, condition(1, 0, false, Orientation::kFacing)), bimanual));
  // Balance: more bimanual, fewer hand-offs.
  EXPECT_GT(share(p(right, condition(1, 1, true, Orientation::kFacing)), bimanual), share(p(right, base), bimanual));
  EXPECT_LT(share(p(right, condition(1, 1, true, Orientation::kFacing)), handoff), share(p(right, base), handoff));
  // Orientation: the bowl on the left (facing right of it) favours lifting with the left hand.
  EXPECT_GT(share(p(right, condition(1, 1, false, Orientation::kRight)), left_first),
            2.0 * share(p(right, condition(1, 1, false, Orientation::kLeft)), left_first));
  // Handedness: left-handers lift with the left hand far more often, and A is
  // their unimanual strategy as B is the right-handers'.
  EXPECT_GT(share(p(left, base), left_first), 2.0 * share(p(right, base), left_first));
  EXPECT_GT(p(left, base)[0], p(left, base)[1]);
  EXPECT_GT(p(right, base)[1], p(right, base)[0]);
  // The second table is on the right: the placing hand is more often the right one.
  EXPECT_GT(p(right, base)[static_cast<std::size_t>(Strategy::kC)],
            p(right, base)[static_cast<std::size_t>(Strategy::kD)]);
  // A personal bimanual preference shifts the share.
  Participant keen = right;
  keen.preference.bimanual = 1.0;
  EXPECT_GT(share(p(keen, base), bimanual), share(p(right, base), bimanual));
}

TEST(SimStrategyModelTest, TunedInterceptsReproduceTheStudyOnAverage) {
  // Without any per-corpus calibration, the model's expected counts over the
  // study's design, averaged over several draws of 13 participants, are those
  // of Table 4.1 within 20 % (the intercepts were tuned on a large population).
  const auto& target = study_strategy_counts();
  StrategyVector mean{};
  const int seeds = 12;
  for (int seed = 1; seed <= seeds; ++seed) {
    const auto people = make_participants(static_cast<uint64_t>(seed) * 1000 + 7, 13);
    const auto trials = study_design(13);
    const StrategyVector e = expected_strategy_counts(default_strategy_model(), people, trials);
    for (std::size_t s = 0; s < e.size(); ++s) mean[s] += e[s] * 805.0 / 858.0 / seeds;
  }
  for (std::size_t s = 0; s < mean.size(); ++s) {
    if (target[s] < 30) continue;
    EXPECT_NEAR(mean[s], target[s], 0.20 * target[s]) << strategy_label(static_cast<Strategy>(s));
  }
}

TEST(SimStrategyModelTest, CalibrationHitsTheTargets) {
  const auto people = make_participants(99, 13);
  auto trials = study_design(13);
  for (std::size_t i = 0; i < trials.size(); i += 17) trials[i].c7_missing = true;
  StrategyVector targets{};
  for (std::size_t s = 0; s < targets.size(); ++s) targets[s] = 5.0 + 10.0 * static_cast<double>(s);
  double total = 0;
  for (double t : targets) total += t;
  std::size_t usable = 0;
  for (const auto& c : trials) usable += c.c7_missing ? 0 : 1;
  for (double& t : targets) t *= static_cast<double>(usable) / total;
  StrategyModel m = default_strategy_model();
  const double worst = calibrate_intercepts(m, people, trials, targets);
  EXPECT_LT(worst, 1e-6);
  const StrategyVector e = expected_strategy_counts(m, people, trials);
  for (std::size_t s = 0; s < e.size(); ++s) EXPECT_NEAR(e[s], targets[s], 1e-4 * targets[s]);
  EXPECT_EQ(m.intercept[static_cast<std::size_t>(Strategy::kG)], 0.0);
}

TEST(SimStrategyModelTest, AssignmentIsDeterministicAndMatchesCounts) {
  const auto people = make_participants(5, 13);
  auto a = study_design(13), b = study_design(13);
  const auto ra = assign_strategies(a, people, 5), rb = assign_strategies(b, people, 5);
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i].strategy, b[i].strategy);
  EXPECT_EQ(ra.counts, rb.counts);
  EXPECT_LE(ra.max_relative_error, 0.10);
  int total = 0;
  for (int c : ra.counts) total += c;
  EXPECT_EQ(total, 858);
  // Without matching: a single plain draw from the model.
  auto c = study_design(13);
  StrategyAssignment plain;
  plain.calibrate = false;
  plain.match_counts = false;
  EXPECT_EQ(assign_strategies(c, people, 5, default_strategy_model(), plain).attempts, 1);
}

}  // namespace
}  // namespace motion::sim
