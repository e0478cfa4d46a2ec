// Augmentation invariants (report 5.3): rotation keeps every marker-pair
// distance and the bowl's start, scaling multiplies them all by one factor
// about the per-frame body centre, translation keeps relative positions;
// ranges, determinism per seed, copy counts, NaN handling, portability.
#include "core/mocap/dataset/augmentation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "core/mocap/dataset/synthetic_carry.h"

namespace motion {
namespace {

constexpr int kBowl = 15;

Trial sample_trial(uint64_t seed = 1) {
  SyntheticCarryOptions o;
  o.id = "P01_T01";
  o.duration_s = 2.0;
  o.move_start_s = 0.3;
  o.move_end_s = 1.8;
  o.seed = seed;
  Trial t = make_synthetic_carry(o);
  t.labels.participant = "P01";
  t.labels.weight = "heavy";
  return t;
}

Eigen::Vector3d pos(const Trial& t, int64_t f, int64_t m) { return {t.at(f, m, 0), t.at(f, m, 1), t.at(f, m, 2)}; }

double pair_distance(const Trial& t, int64_t f, int64_t i, int64_t j) { return (pos(t, f, i) - pos(t, f, j)).norm(); }

AugmentationOptions only(bool translate, bool scale, bool rotate) {
  AugmentationOptions o;
  o.translate = translate;
  o.scale = scale;
  o.rotate = rotate;
  o.keep_original = false;
  return o;
}

TEST(AugmentationTest, PortableUniformMatchesTheStandardSequence) {
  // The 10000th output of a default-constructed std::mt19937_64 is fixed by the standard.
  Rng rng;
  rng.discard(9999);
  EXPECT_EQ(rng(), 9981545732273789042ull);
  Rng a(5489);
  EXPECT_EQ(uniform01(a), static_cast<double>(14514284786278117030ull >> 11) * 0x1.0p-53);
}

TEST(AugmentationTest, RotationKeepsDistancesAndTheBowlStart) {
  const Trial t = sample_trial();
  std::vector<AugmentationParams> params;
  const std::vector<Trial> copies = augment(t, only(false, false, true), 7, std::nullopt, &params);
  ASSERT_EQ(copies.size(), 10u);
  const Eigen::Vector2d pivot = rotation_pivot(t);
  for (std::size_t k = 0; k < copies.size(); ++k) {
    const Trial& r = copies[k];
    const double angle = params[k].angle_rad;
    EXPECT_GE(angle, 0.0);
    EXPECT_LE(angle, std::numbers::pi / 3);
    EXPECT_EQ(params[k].scale, 1.0);
    EXPECT_EQ(params[k].dx_m, 0.0);
    // The bowl's start stays where it was; z never changes.
    EXPECT_NEAR(r.at(0, kBowl, 0), pivot.x(), 1e-12);
    EXPECT_NEAR(r.at(0, kBowl, 1), pivot.y(), 1e-12);
    for (int64_t f = 0; f < t.frames; f += 17) {
      for (int64_t i = 0; i < 16; ++i) {
        EXPECT_EQ(r.at(f, i, 2), t.at(f, i, 2));
        for (int64_t j = i + 1; j < 16; ++j) EXPECT_NEAR(pair_distance(r, f, i, j), pair_distance(t, f, i, j), 1e-12);
      }
      // The angle recovered from the shoulder line is the drawn one (counter-clockwise).
      const Eigen::Vector3d a = pos(t, f, 5) - pos(t, f, 6), b = pos(r, f, 5) - pos(r, f, 6);
      double turned = std::atan2(b.y(), b.x()) - std::atan2(a.y(), a.x());
      turned = std::remainder(turned, 2 * std::numbers::pi);
      EXPECT_NEAR(turned, angle, 1e-9);
    }
  }
}

TEST(AugmentationTest, ScalingMultipliesEveryDistanceByOneFactorAboutTheBodyCentre) {
  const Trial t = sample_trial();
  std::vector<AugmentationParams> params;
  const std::vector<Trial> copies = augment(t, only(false, true, false), 8, std::nullopt, &params);
  const std::vector<Eigen::Vector3d> centres = scale_centres(t);
  for (std::size_t k = 0; k < copies.size(); ++k) {
    const double s = params[k].scale;
    EXPECT_GE(s, 0.85);
    EXPECT_LE(s, 1.15);
    const std::vector<Eigen::Vector3d> scaled_centres = scale_centres(copies[k]);
    for (int64_t f = 0; f < t.frames; f += 13) {
      EXPECT_LT((scaled_centres[static_cast<std::size_t>(f)] - centres[static_cast<std::size_t>(f)]).norm(), 1e-12);
      for (int64_t i = 0; i < 16; ++i)
        for (int64_t j = i + 1; j < 16; ++j)
          EXPECT_NEAR(pair_distance(copies[k], f, i, j), s * pair_distance(t, f, i, j), 1e-12);
    }
  }
  // The centre is the midpoint of the shoulder centre and the hip centre.
  const Eigen::Vector3d shoulder = 0.5 * (pos(t, 9, 5) + pos(t, 9, 6));
  const Eigen::Vector3d hip = 0.25 * (pos(t, 9, 7) + pos(t, 9, 8) + pos(t, 9, 9) + pos(t, 9, 10));
  EXPECT_LT((centres[9] - 0.5 * (shoulder + hip)).norm(), 1e-12);
}

TEST(AugmentationTest, ScalingAboutTheFloorScalesHeightsAndKeepsTheCentresGroundPoint) {
  const Trial t = sample_trial();
  AugmentationParams p;
  p.scale = 0.85;
  p.scale_about_floor = true;
  const Trial small = apply_augmentation(t, p);
  p.scale_about_floor = false;
  const Trial trunk = apply_augmentation(t, p);
  const std::vector<Eigen::Vector3d> centres = scale_centres(t);
  for (int64_t f = 0; f < t.frames; f += 17) {
    const Eigen::Vector3d c = centres[static_cast<std::size_t>(f)];
    for (int64_t m = 0; m < 16; ++m) {
      // Heights scale about the floor (z = 0); x and y about the centre, as the study's scaling.
      EXPECT_NEAR(small.at(f, m, 2), 0.85 * t.at(f, m, 2), 1e-12);
      EXPECT_NEAR(small.at(f, m, 0), c.x() + 0.85 * (t.at(f, m, 0) - c.x()), 1e-12);
      EXPECT_NEAR(small.at(f, m, 0), trunk.at(f, m, 0), 1e-12);
    }
  }
  // A toe near the floor stays above it; the study's centre puts it below.
  const int64_t ltoe = 13;
  EXPECT_GT(t.at(0, ltoe, 2), 0);
  EXPECT_GT(small.at(0, ltoe, 2), 0);
  p.scale = 1.15;
  EXPECT_LT(apply_augmentation(t, p).at(0, ltoe, 2), t.at(0, ltoe, 2) - 0.05);
  AugmentationOptions o;
  o.scale_about_floor = true;
  Rng rng(3);
  EXPECT_TRUE(draw_augmentation(rng, o).scale_about_floor);
}

TEST(AugmentationTest, TranslationKeepsRelativePositions) {
  const Trial t = sample_trial();
  std::vector<AugmentationParams> params;
  const std::vector<Trial> copies = augment(t, only(true, false, false), 9, std::nullopt, &params);
  for (std::size_t k = 0; k < copies.size(); ++k) {
    const AugmentationParams& p = params[k];
    EXPECT_LE(std::abs(p.dx_m), 0.20);
    EXPECT_LE(std::abs(p.dy_m), 0.20);
    for (int64_t f = 0; f < t.frames; f += 11)
      for (int64_t m = 0; m < 16; ++m) {
        const Eigen::Vector3d d = pos(copies[k], f, m) - pos(t, f, m);
        EXPECT_NEAR(d.x(), p.dx_m, 1e-12);
        EXPECT_NEAR(d.y(), p.dy_m, 1e-12);
        EXPECT_EQ(d.z(), 0.0);
      }
  }
}

TEST(AugmentationTest, DrawsStayInTheirRangesAndCoverThem) {
  Rng rng(123);
  AugmentationOptions o;
  double min_a = 1e9, max_a = -1e9, min_s = 1e9, max_s = -1e9, min_x = 1e9, max_x = -1e9;
  for (int i = 0; i < 5000; ++i) {
    const AugmentationParams p = draw_augmentation(rng, o);
    min_a = std::min(min_a, p.angle_rad), max_a = std::max(max_a, p.angle_rad);
    min_s = std::min(min_s, p.scale), max_s = std::max(max_s, p.scale);
    min_x = std::min({min_x, p.dx_m, p.dy_m}), max_x = std::max({max_x, p.dx_m, p.dy_m});
  }
  const double sixty = std::numbers::pi / 3;
  EXPECT_GE(min_a, 0.0);
  EXPECT_LE(max_a, sixty);
  EXPECT_LT(min_a, 0.01 * sixty);
  EXPECT_GT(max_a, 0.99 * sixty);
  EXPECT_GE(min_s, 0.85);
  EXPECT_LE(max_s, 1.15);
  EXPECT_LT(min_s, 0.86);
  EXPECT_GT(max_s, 1.14);
  EXPECT_GE(min_x, -0.20);
  EXPECT_LE(max_x, 0.20);
  EXPECT_LT(min_x, -0.19);
  EXPECT_GT(max_x, 0.19);

  o.rotate_both_directions = true;
  int negative = 0;
  for (int i = 0; i < 1000; ++i) {
    const double a = draw_augmentation(rng, o).angle_rad;
    EXPECT_LE(std::abs(a), sixty);
    negative += a < 0;
  }
  EXPECT_GT(negative, 400);
  EXPECT_LT(negative, 600);
}

TEST(AugmentationTest, DisablingOneKindDoesNotChangeTheOthers) {
  Rng a(5), b(5);
  const AugmentationParams all = draw_augmentation(a, AugmentationOptions{});
  const AugmentationParams no_scale = draw_augmentation(b, only(true, false, true));
  EXPECT_EQ(all.dx_m, no_scale.dx_m);
  EXPECT_EQ(all.dy_m, no_scale.dy_m);
  EXPECT_EQ(all.angle_rad, no_scale.angle_rad);
  EXPECT_EQ(no_scale.scale, 1.0);
}

TEST(AugmentationTest, DeterministicPerSeedAndSeedsDiffer) {
  const Trial t = sample_trial();
  const AugmentationOptions o = AugmentationOptions::classification();
  const std::vector<Trial> a = augment(t, o, 42), b = augment(t, o, 42), c = augment(t, o, 43);
  ASSERT_EQ(a.size(), 10u);
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k].positions, b[k].positions);
  EXPECT_EQ(a[0].positions, c[0].positions);  // both the original
  for (std::size_t k = 1; k < a.size(); ++k) EXPECT_NE(a[k].positions, c[k].positions);
  for (std::size_t k = 2; k < a.size(); ++k) EXPECT_NE(a[k].positions, a[1].positions);
}

TEST(AugmentationTest, CopiesKeepTheOriginalOnceWithLabels) {
  const Trial t = sample_trial();
  const std::vector<Trial> cls = augment(t, AugmentationOptions::classification(), 1);
  ASSERT_EQ(cls.size(), 10u);
  EXPECT_EQ(cls[0].positions, t.positions);
  EXPECT_EQ(cls[0].id, t.id);
  for (std::size_t k = 1; k < cls.size(); ++k) {
    EXPECT_NE(cls[k].positions, t.positions);
    EXPECT_EQ(cls[k].id, t.id + "#aug" + std::to_string(k));
    EXPECT_EQ(cls[k].labels, t.labels);
    EXPECT_EQ(cls[k].frames, t.frames);
    EXPECT_EQ(cls[k].frame_rate_hz, t.frame_rate_hz);
  }
  EXPECT_EQ(augment(t, AugmentationOptions::synthesis(), 1).size(), 27u);
  AugmentationOptions all_new = AugmentationOptions::classification();
  all_new.keep_original = false;
  for (const Trial& c : augment(t, all_new, 1)) EXPECT_NE(c.positions, t.positions);

  const std::vector<Trial> batch =
      augment_all({t, sample_trial(2), sample_trial(3)}, AugmentationOptions::classification(), 5);
  EXPECT_EQ(batch.size(), 30u);
  EXPECT_EQ(batch[10].positions, sample_trial(2).positions);
  EXPECT_EQ(augment_all({t}, AugmentationOptions::classification(), 5)[3].positions, batch[3].positions);
}

TEST(AugmentationTest, NaNStaysNaN) {
  Trial t = sample_trial();
  t.at(20, 3, 0) = std::numeric_limits<double>::quiet_NaN();  // partial: x only
  for (int a = 0; a < 3; ++a) t.at(21, 4, a) = std::numeric_limits<double>::quiet_NaN();
  for (int a = 0; a < 3; ++a) t.at(22, 5, a) = std::numeric_limits<double>::quiet_NaN();  // LSHO: centre frame lost
  AugmentationOptions o = AugmentationOptions::classification();
  o.keep_original = false;
  for (const Trial& c : augment(t, o, 3)) {
    for (int a = 0; a < 3; ++a) {
      EXPECT_TRUE(std::isnan(c.at(20, 3, a)));
      EXPECT_TRUE(std::isnan(c.at(21, 4, a)));
      EXPECT_TRUE(std::isnan(c.at(22, 5, a)));
    }
    EXPECT_TRUE(c.present(22, 6));  // the rest of the frame is still transformed
    int64_t finite = 0;
    for (double v : c.positions) finite += std::isfinite(v);
    EXPECT_EQ(finite, static_cast<int64_t>(t.positions.size()) - 9);
  }
}

TEST(AugmentationTest, ExplicitPivotForSampledSequences) {
  const Trial t = sample_trial();
  const Eigen::Vector2d pivot(-1.0, 2.0);
  AugmentationParams p;
  p.angle_rad = std::numbers::pi / 2;
  const Trial r = apply_augmentation(t, p, pivot);
  // A quarter turn about (-1, 2): (x, y) -> (-1 - (y - 2), 2 + (x + 1)).
  EXPECT_NEAR(r.at(5, 0, 0), -1.0 - (t.at(5, 0, 1) - 2.0), 1e-12);
  EXPECT_NEAR(r.at(5, 0, 1), 2.0 + (t.at(5, 0, 0) + 1.0), 1e-12);
  EXPECT_THROW(rotation_pivot(Trial::empty({"BOWL"}, 3, 100.0)), std::invalid_argument);
  // Identity parameters need neither a pivot nor a body.
  const Trial bowl_only = Trial::empty({"X"}, 2, 100.0);
  EXPECT_NO_THROW(apply_augmentation(bowl_only, AugmentationParams{}));
}

}  // namespace
}  // namespace motion
