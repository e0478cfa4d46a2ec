// The held-out scene grid: its scenes, the holes about them, and the
// training trials they remove.
#include "core/generate/held_out_scene_grid.h"

#include <gtest/gtest.h>

#include <cmath>

namespace motion {
namespace {

TEST(HeldOutSceneGridTest, TwentyFourScenesAwayFromTheStudyLayout) {
  const auto& grid = held_out_scene_grid();
  ASSERT_EQ(grid.size(), 24u);
  const SceneValues study{1.0, 0.0, 0.75, 0.75};
  EXPECT_FALSE(near_held_out_scene(study));
  for (const SceneGridPoint& p : grid) {
    const SceneValues v = scene_values(p);
    EXPECT_NEAR(scene_distance_m(v), p.distance_m, 1e-12);
    EXPECT_TRUE(near_held_out_scene(v));
  }
  // 1.6 m at 45 degrees to the left: x = y = 1.131 m.
  const SceneValues left = scene_values({1.6, 45, 0.65, 0.95});
  EXPECT_NEAR(left[0], 1.6 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(left[1], 1.6 / std::sqrt(2.0), 1e-12);
}

TEST(HeldOutSceneGridTest, TheHoleIsTenPercentTenDegreesAndFiveCentimetres) {
  const auto at = [](double distance, double angle, double start, double end) {
    return near_held_out_scene(scene_values({distance, angle, start, end}));
  };
  EXPECT_TRUE(at(1.6 * 1.09, 45, 0.65, 0.95));
  EXPECT_FALSE(at(1.6 * 1.11, 45, 0.65, 0.95));
  EXPECT_TRUE(at(1.6, 54, 0.65, 0.95));
  EXPECT_FALSE(at(1.6, 56, 0.65, 0.95));
  EXPECT_TRUE(at(1.6, -135 - 9, 0.65, 0.95));  // across the +/-180 degree seam: -144 is 9 from -135
  EXPECT_FALSE(at(2.4, 179, 0.65, 0.95));
  EXPECT_TRUE(at(1.6, 45, 0.69, 0.91));
  EXPECT_FALSE(at(1.6, 45, 0.71, 0.95));
  EXPECT_FALSE(at(1.6, 45, 0.65, 0.65));  // the heights of another grid scene, at this one's place
}

TEST(HeldOutSceneGridTest, TrialsNearAGridSceneAreDropped) {
  const auto trial_at = [](const SceneValues& v) {
    SynthesisTrial t;
    t.labels.size = "M";
    t.features = FeatureMatrix::Zero(32, 48);
    const double above = bowl_marker_above_table_m("M");
    // Waist markers facing +x (left is +y); the bowl from the origin to the scene's end.
    for (int f = 0; f < 32; ++f) {
      for (int m : {7, 9}) t.features(f, 3 * m + 1) = 0.15;    // LASI, LPSI
      for (int m : {8, 10}) t.features(f, 3 * m + 1) = -0.15;  // RASI, RPSI
      const double w = f / 31.0;
      t.features(f, 45) = w * v[0];
      t.features(f, 46) = w * v[1];
      t.features(f, 47) = (1 - w) * v[2] + w * v[3] + above;
    }
    return t;
  };
  const SynthesisTrial near = trial_at(scene_values({0.8, -45, 0.95, 0.65}));
  const SynthesisTrial far = trial_at({1.0, 0.0, 0.75, 0.75});
  const SceneValues measured = measure_scene(near.features, bowl_marker_above_table_m("M"));
  EXPECT_NEAR(scene_distance_m(measured), 0.8, 1e-5);
  const std::vector<const SynthesisTrial*> kept = without_held_out_scenes({&near, &far, &near});
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_EQ(kept[0], &far);
}

}  // namespace
}  // namespace motion
