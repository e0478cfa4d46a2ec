// Kinematic features, their FID and the weight effects, on small motions
// whose answers are known.
#include "core/generate/kinematic_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace motion {
namespace {

constexpr int kLhnd = 11, kRhnd = 12, kBowl = 15;

// An upright body (C7 above the waist) standing still, hands 0.4 m apart at
// 1 m, the bowl between them carried `carry_m` along +x over the frames.
TimedMotion carry(double carry_m, double duration_s, const std::string& weight, double bowl_z = 1.0) {
  TimedMotion m;
  m.features = FeatureMatrix::Zero(5, 48);
  m.duration_s = duration_s;
  m.weight = weight;
  for (int t = 0; t < 5; ++t) {
    for (int k = 0; k < 4; ++k) m.features(t, 3 * k + 2) = 1.7f;    // head
    m.features(t, 3 * 4 + 2) = 1.5f;                                // C7
    for (int k = 7; k <= 10; ++k) m.features(t, 3 * k + 2) = 1.0f;  // waist
    const auto x = static_cast<float>(carry_m * t / 4.0);
    m.features(t, 3 * kBowl) = x;
    m.features(t, 3 * kBowl + 2) = static_cast<float>(bowl_z);
    m.features(t, 3 * kLhnd) = x;
    m.features(t, 3 * kLhnd + 1) = 0.2f;
    m.features(t, 3 * kLhnd + 2) = 1.0f;
    m.features(t, 3 * kRhnd) = x;
    m.features(t, 3 * kRhnd + 1) = -0.2f;
    m.features(t, 3 * kRhnd + 2) = 1.0f;
  }
  return m;
}

TEST(KinematicMetricsTest, FeaturesOfAKnownCarry) {
  const TimedMotion m = carry(2.0, 4.0, "heavy");
  const Eigen::VectorXd f = kinematic_features(m.features, m.duration_s);
  ASSERT_EQ(f.size(), kKinematicFeatures);
  EXPECT_NEAR(f[0], 0.5, 1e-6);   // left hand: 0.5 m per 1 s step
  EXPECT_NEAR(f[5], 0.5, 1e-6);   // bowl, largest
  EXPECT_NEAR(f[6], 0.0, 1e-6);   // pelvis still
  EXPECT_NEAR(f[12], 1.0, 1e-6);  // bowl height
  EXPECT_NEAR(f[13], 1.7, 1e-6);  // head height
  EXPECT_NEAR(f[16], 0.4, 1e-6);  // hand to hand
  EXPECT_NEAR(f[17], 0.2, 1e-6);  // left hand to bowl
  EXPECT_NEAR(f[20], 0.0, 1e-6);  // upright
  EXPECT_DOUBLE_EQ(f[21], 4.0);
  EXPECT_THROW(kinematic_features(m.features, 0.0), std::invalid_argument);
  EXPECT_THROW(kinematic_features(FeatureMatrix::Zero(1, 48), 1.0), std::invalid_argument);
}

TEST(KinematicMetricsTest, FidIsSmallForTheSameMotionsAndGrowsWithADifference) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(0.8, 1.2);
  std::vector<TimedMotion> train, same, higher;
  for (int i = 0; i < 200; ++i) {
    const double d = u(rng), z = u(rng);
    train.push_back(carry(d, 2 * u(rng), "heavy", z));
    same.push_back(carry(u(rng), 2 * u(rng), "heavy", u(rng)));
    higher.push_back(carry(u(rng), 2 * u(rng), "heavy", u(rng) + 0.3));
  }
  const std::vector<TimedMotion> reference(train.begin(), train.begin() + 50);
  const std::vector<TimedMotion> held_out(same.begin(), same.begin() + 50);
  const KinematicFid a = kinematic_fid(same, train, held_out, reference);
  const KinematicFid b = kinematic_fid(higher, train, held_out, reference);
  EXPECT_LT(a.fid_train, 0.5);
  EXPECT_GT(b.fid_train, 10 * a.fid_train + 1.0);
  EXPECT_GT(b.fid_matched, a.fid_matched);
  EXPECT_DOUBLE_EQ(a.fid_matched_floor, b.fid_matched_floor);
  // The bowl 0.3 m higher: its height features stand out, the hands' speeds do not.
  ASSERT_EQ(b.mean_gap_sd.size(), static_cast<std::size_t>(kKinematicFeatures));
  EXPECT_STREQ(kinematic_feature_names()[12], "BOWL height");
  EXPECT_GT(b.mean_gap_sd[12], 2.0);
  EXPECT_LT(std::abs(b.mean_gap_sd[0]), 0.5);
  EXPECT_TRUE(std::isnan(kinematic_fid(same, {train[0]}, held_out, reference).fid_train));
}

// The waist 1 m up; the toes 0.1 m to each side on the floor.
TimedMotion walker(double pelvis_m, double toes_m) {
  TimedMotion m;
  m.features = FeatureMatrix::Zero(5, 48);
  m.duration_s = 2.0;
  for (int t = 0; t < 5; ++t) {
    for (int k = 7; k <= 10; ++k) {
      m.features(t, 3 * k) = static_cast<float>(pelvis_m * t / 4.0);
      m.features(t, 3 * k + 2) = 1.0f;
    }
    for (int k : {13, 14}) {
      m.features(t, 3 * k) = static_cast<float>(toes_m * t / 4.0);
      m.features(t, 3 * k + 1) = k == 13 ? 0.1f : -0.1f;
    }
  }
  return m;
}

TEST(KinematicMetricsTest, SteppingIsTheToesTravelOverThePelvissOnTheMotionsThatTravel) {
  // Feet that travel with the body, feet that stay while it slides, and a carry without walking.
  const Stepping walking = stepping({walker(1.0, 1.0), walker(2.0, 2.0), walker(0.2, 0.0)});
  EXPECT_EQ(walking.motions, 2);
  EXPECT_NEAR(walking.toe_over_pelvis, 1.0, 1e-6);
  const Stepping sliding = stepping({walker(1.0, 0.0), walker(1.5, 0.3), walker(2.0, 0.2)});
  EXPECT_NEAR(sliding.toe_over_pelvis, 0.1, 1e-6);  // the median of 0, 0.2 and 0.1
  // The slide to 2 m leaves the toes 2 m behind the pelvis: the legs' 99th percentile.
  EXPECT_NEAR(sliding.leg_p99_m, std::hypot(1.8, 0.1, 1.0), 1e-5);
  const Stepping none = stepping({walker(0.2, 0.0)});
  EXPECT_EQ(none.motions, 0);
  EXPECT_TRUE(std::isnan(none.toe_over_pelvis));
  EXPECT_NEAR(none.leg_p99_m, std::hypot(0.2, 0.1, 1.0), 1e-5);
  // The toes' speeds are features of their own.
  const Eigen::VectorXd f = kinematic_features(walker(1.0, 1.0).features, 2.0);
  EXPECT_STREQ(kinematic_feature_names()[22], "LTOE mean speed");
  EXPECT_NEAR(f[22], 0.5, 1e-6);
  EXPECT_NEAR(kinematic_features(walker(1.0, 0.0).features, 2.0)[24], 0.0, 1e-6);
}

TEST(KinematicMetricsTest, WeightEffectsAreTheLastLabelsMeanMinusTheFirsts) {
  const std::vector<TimedMotion> motions{carry(2.0, 4.0, "heavy"), carry(1.0, 4.0, "heavy"),
                                         carry(1.0, 4.0, "heaviest"), carry(1.0, 1.0, "heavier")};
  const WeightEffects e = weight_effects(motions, {"heavy", "heavier", "heaviest"});
  EXPECT_NEAR(e.tempo_mps.at("heavy"), 0.375, 1e-6);
  EXPECT_NEAR(e.tempo_mps.at("heavier"), 1.0, 1e-6);
  EXPECT_NEAR(e.tempo_effect_mps, 0.25 - 0.375, 1e-6);
  EXPECT_NEAR(e.flexion_effect_deg, 0.0, 1e-6);
  EXPECT_TRUE(std::isnan(weight_effects({motions[0]}, {"heavy", "heaviest"}).tempo_effect_mps));
}

TEST(KinematicMetricsTest, AWeightEffectsErrorComesFromBothEndsSpreads) {
  // Tempos (m/s): heavy 0.5 and 0.25 (variance 1/32 over 2), heaviest 0.25, 0.25 and 1.0 (variance 3/16 over 3).
  const std::vector<TimedMotion> motions{carry(2.0, 4.0, "heavy"),    carry(1.0, 4.0, "heavy"),
                                         carry(1.0, 4.0, "heaviest"), carry(1.0, 4.0, "heaviest"),
                                         carry(1.0, 1.0, "heaviest"), carry(1.0, 1.0, "heavier")};
  const WeightEffects e = weight_effects(motions, {"heavy", "heavier", "heaviest"});
  EXPECT_NEAR(e.tempo_effect_mps, 0.5 - 0.375, 1e-6);
  EXPECT_NEAR(e.tempo_effect_se_mps, std::sqrt(1.0 / 32 / 2 + 3.0 / 16 / 3), 1e-6);
  EXPECT_NEAR(e.flexion_effect_se_deg, 0.0, 1e-6);  // every carry leans alike
  // One motion at an end: an effect, but no error.
  const WeightEffects lone = weight_effects({motions[0], motions[1], motions[2]}, {"heavy", "heaviest"});
  EXPECT_NEAR(lone.tempo_effect_mps, 0.25 - 0.375, 1e-6);
  EXPECT_TRUE(std::isnan(lone.tempo_effect_se_mps));
}

}  // namespace
}  // namespace motion
