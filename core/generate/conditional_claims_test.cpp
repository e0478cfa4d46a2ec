#include "core/generate/conditional_claims.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/mocap/dataset/synthetic_carry.h"
#include "core/mocap/naming/label_vocabulary.h"
#include "core/mocap/naming/markers.h"
#include "core/mocap/preprocessing/motion_window.h"
#include "core/mocap/preprocessing/sampling.h"

namespace motion {
namespace {

// A synthetic carry as the synthesis corpus holds it (32 frames over its window).
SynthesisTrial synthesis_trial(uint64_t seed, const std::string& weight, const std::string& balance,
                               const std::string& strategy) {
  SyntheticCarryOptions o;
  o.seed = seed;
  o.id = "t" + std::to_string(seed);
  const Trial raw = make_synthetic_carry(o);
  const SynthesisSample s = sample_synthesis(raw, motion_window(raw));
  SynthesisTrial t;
  t.id = o.id;
  t.labels.weight = weight;
  t.labels.balance = balance;
  t.labels.strategy = strategy;
  t.features = to_feature_matrix(s.sequence);
  t.duration_s = s.duration_s;
  return t;
}

TEST(ConditionalClaims, StrategyGroupsFollowTheVocabulary) {
  for (const std::string& s : strategy_labels()) EXPECT_FALSE(strategy_group(s).empty()) << s;
  EXPECT_EQ(strategy_group("A"), "unimanual");
  EXPECT_EQ(strategy_group("D"), "hand-off");
  EXPECT_EQ(strategy_group("G"), "bimanual");
  EXPECT_EQ(strategy_group("I"), "bimanual");
  EXPECT_EQ(strategy_group("Z"), "");
}

TEST(ConditionalClaims, TrunkFlexionIsTheAngleOfHipToC7FromTheVertical) {
  Trial t = from_feature_matrix(FeatureMatrix::Zero(2, 48), 30);
  const int64_t c7 = t.required_marker_index("C7");
  // Frame 0 upright, frame 1 leaning 30 degrees forward: mean 15.
  t.at(0, c7, 2) = 0.5;
  t.at(1, c7, 0) = 0.5 * std::sin(std::numbers::pi / 6);
  t.at(1, c7, 2) = 0.5 * std::cos(std::numbers::pi / 6);
  EXPECT_NEAR(trunk_flexion_deg(t), 15, 1e-9);
  // A frame with C7 on the hip centre has no direction and is skipped.
  t.at(0, c7, 2) = 0;
  EXPECT_NEAR(trunk_flexion_deg(t), 30, 1e-9);
}

TEST(ConditionalClaims, ARecordingHoldsTheMotionBetweenTwoStillPhases) {
  const SynthesisTrial s = synthesis_trial(1, "heavy", "balanced", "B");
  const Trial motion = from_feature_matrix(s.features, 31 / s.duration_s);
  const Trial r = carry_recording(motion, s.duration_s, 100, 1.5);
  EXPECT_EQ(r.frames, static_cast<int64_t>(std::floor((s.duration_s + 3) * 100)) + 1);
  EXPECT_DOUBLE_EQ(r.frame_rate_hz, 100);
  const int64_t bowl = r.required_marker_index("BOWL");
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(r.at(0, bowl, a), motion.at(0, bowl, a), 1e-6);
    EXPECT_NEAR(r.at(149, bowl, a), motion.at(0, bowl, a), 1e-6);
    EXPECT_NEAR(r.at(r.frames - 1, bowl, a), motion.at(31, bowl, a), 1e-6);
  }
  // The bowl moves only between the still phases, so the motion window finds the carry.
  const MotionWindow w = motion_window(r);
  EXPECT_GT(w.start_s(), 1.3);
  EXPECT_LT(w.end_s(), 1.7 + s.duration_s);
  EXPECT_THROW(carry_recording(motion, 0), std::invalid_argument);
  EXPECT_THROW(carry_recording(motion, s.duration_s, 0), std::invalid_argument);
}

TEST(ConditionalClaims, IdenticalSetsAgreeAndTheClassifierMustReadStrategy) {
  const ConditionSchema schema = ConditionSchema::study();
  std::vector<SynthesisTrial> trials = {synthesis_trial(1, "heavy", "balanced", "B"),
                                        synthesis_trial(2, "heaviest", "unbalanced", "G"),
                                        synthesis_trial(3, "heaviest", "unbalanced", "A")};
  std::vector<const SynthesisTrial*> real;
  std::vector<GeneratedMotion> generated;
  for (const SynthesisTrial& t : trials) {
    real.push_back(&t);
    generated.push_back(
        {from_feature_matrix(t.features, 31 / t.duration_s, t.id), t.duration_s, schema.labels_of(t.labels)});
  }
  const ClassifierModel strategy(Task::kStrategy, ClassifierArchitecture::kHierarchical, 7);
  const ConditionalClaims c = measure_conditional_claims(schema, generated, real, strategy);
  ASSERT_EQ(c.cells.size(), 6u);
  int64_t motions = 0;
  for (const CellClaims& cell : c.cells) {
    EXPECT_DOUBLE_EQ(cell.strategy_tv_distance, 0) << cell.cell;
    EXPECT_EQ(cell.generated.motions, cell.real.motions);
    motions += cell.real.motions + cell.real.unreadable;
    if (cell.real.motions == 0) continue;
    double sum = 0;
    for (const auto& [k, v] : cell.generated.group_shares) sum += v;
    EXPECT_NEAR(sum, 1, 1e-12) << cell.cell;
  }
  EXPECT_EQ(motions, 3);
  EXPECT_EQ(c.real_flexion.at("heaviest").n, 2);
  EXPECT_DOUBLE_EQ(c.generated_flexion.at("heaviest").mean_deg, c.real_flexion.at("heaviest").mean_deg);
  const ClassifierModel weight(Task::kWeight, ClassifierArchitecture::kHierarchical, 7);
  EXPECT_THROW(measure_conditional_claims(schema, generated, real, weight), std::invalid_argument);
}

}  // namespace
}  // namespace motion
