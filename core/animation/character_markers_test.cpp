// The character's markers: every canonical marker in every frame, the hands
// and toes where the rig puts them, in trial axes.
#include "core/animation/character_markers.h"

#include <gtest/gtest.h>

#include "tests/support/simulated_trials.h"

namespace motion {
namespace {

TEST(CharacterMarkersTest, PlacesEveryMarkerWhereTheRigIsInTrialAxes) {
  const CharacterAnimation a = animate_character(test::simulated_study_trial(), {30, RootMotion::kWorld, 1.75});
  const Trial t = character_markers(a);
  ASSERT_EQ(t.frames, a.frames);
  ASSERT_EQ(t.markers(), 16);
  EXPECT_DOUBLE_EQ(t.frame_rate_hz, 30);
  for (int64_t f = 0; f < t.frames; ++f) {
    for (int64_t m = 0; m < t.markers(); ++m) ASSERT_TRUE(t.present(f, m));
    const BoneTransforms w = bone_world_transforms(a, f);
    const Eigen::Vector3d toe = w[bone_index(HumanoidBone::kRightToes)].position;
    const int64_t rtoe = t.marker_index("RTOE");
    EXPECT_DOUBLE_EQ(t.at(f, rtoe, 0), toe.x());
    EXPECT_DOUBLE_EQ(t.at(f, rtoe, 1), -toe.z());
    EXPECT_DOUBLE_EQ(t.at(f, rtoe, 2), toe.y());
    const Eigen::Vector3d hand = rig_hand_marker(a.rig, w, 0);
    EXPECT_DOUBLE_EQ(t.at(f, t.marker_index("LHND"), 2), hand.y());
  }
  // The head is above the waist, the toes near the floor (z up).
  EXPECT_GT(t.at(0, t.marker_index("LFHD"), 2), t.at(0, t.marker_index("LASI"), 2) + 0.5);
  EXPECT_LT(t.at(0, t.marker_index("LTOE"), 2), 0.1);
}

}  // namespace
}  // namespace motion
