// The plausibility figures of marker trajectories: a rigid body keeps its
// distances, the bowl-hand distance is read while the bowl moves, a planted
// toe that slides is measured, and a still motion has nothing to measure.
#include "core/eval/motion_plausibility.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/mocap/dataset/synthetic_carry.h"
#include "tests/support/error_of.h"

namespace motion {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using testing_support::error_of;

const std::vector<std::string> kMarkers = {"LFHD", "RFHD", "LBHD", "RBHD", "C7",   "LSHO", "RSHO", "LASI",
                                           "RASI", "LPSI", "RPSI", "LHND", "RHND", "LTOE", "RTOE", "BOWL"};

// Every marker at its own fixed point, `frames` frames at 10 Hz.
Trial still_motion(int64_t frames) {
  Trial t = Trial::empty(kMarkers, frames, 10.0);
  t.id = "still";
  for (int64_t f = 0; f < frames; ++f) {
    for (int64_t m = 0; m < t.markers(); ++m) {
      t.at(f, m, 0) = 0.1 * static_cast<double>(m);
      t.at(f, m, 1) = 0.05 * static_cast<double>(m % 4);
      t.at(f, m, 2) = m == 13 || m == 14 ? 0.0 : 1.0 + 0.02 * static_cast<double>(m);
    }
  }
  return t;
}

TEST(MotionPlausibilityTest, ASyntheticCarryIsRigidAndHoldsTheBowl) {
  const MotionPlausibility p = motion_plausibility({make_synthetic_carry()});
  EXPECT_EQ(p.motions, 1);
  EXPECT_LT(p.head_rigid_std_m, 0.01);
  EXPECT_GT(p.bowl_hand_distance_m, 0.0);
  EXPECT_LT(p.bowl_hand_distance_m, 0.3);
}

TEST(MotionPlausibilityTest, AStillMotionHasNoSpreadNoSlidingAndNoBowlHandDistance) {
  const MotionPlausibility p = motion_plausibility({still_motion(11)});
  // The spread is sqrt(E[d^2] - E[d]^2): zero up to the rounding of that difference.
  EXPECT_NEAR(p.head_rigid_std_m, 0.0, 1e-6);
  EXPECT_NEAR(p.shoulder_rigid_std_m, 0.0, 1e-6);
  EXPECT_NEAR(p.waist_rigid_std_m, 0.0, 1e-6);
  EXPECT_TRUE(std::isnan(p.bowl_hand_distance_m)) << "the bowl never moves";
  EXPECT_EQ(p.foot_sliding_mps, 0.0);
  const MotionPlausibility none = motion_plausibility({});
  EXPECT_EQ(none.motions, 0);
  EXPECT_EQ(none.foot_sliding_mps, 0.0);
}

TEST(MotionPlausibilityTest, BowlHandIsReadWhileTheBowlMovesAndSlidingWhileAToeIsPlanted) {
  Trial t = still_motion(11);
  const int64_t bowl = t.required_marker_index("BOWL"), lh = t.required_marker_index("LHND"),
                rh = t.required_marker_index("RHND"), ltoe = t.required_marker_index("LTOE");
  for (int64_t f = 0; f < t.frames; ++f) {
    // The bowl at 0.5 m/s, the left hand 10 cm from it, the right hand 20 cm.
    const double x = 0.05 * static_cast<double>(f);
    t.at(f, bowl, 0) = x;
    t.at(f, lh, 0) = x + 0.1;
    t.at(f, lh, 1) = t.at(f, bowl, 1);
    t.at(f, lh, 2) = t.at(f, bowl, 2);
    t.at(f, rh, 0) = x;
    t.at(f, rh, 1) = t.at(f, bowl, 1) + 0.2;
    t.at(f, rh, 2) = t.at(f, bowl, 2);
    // The left toe slides on the floor at 0.1 m/s; the right one stands still.
    t.at(f, ltoe, 0) = 0.01 * static_cast<double>(f);
  }
  const MotionPlausibility p = motion_plausibility({t});
  EXPECT_NEAR(p.bowl_hand_distance_m, 0.1, 1e-9);
  EXPECT_NEAR(p.foot_sliding_mps, 0.05, 1e-9);  // the mean over the planted steps of both toes
  // Lifted more than kPlantedHeight from its lowest point, the left toe's steps no longer count.
  for (int64_t f = 1; f < t.frames; ++f) t.at(f, ltoe, 2) = kPlantedHeight + 0.01;
  EXPECT_NEAR(motion_plausibility({t}).foot_sliding_mps, 0.0, 1e-12);
}

TEST(MotionPlausibilityTest, AMissingMarkerIsNamed) {
  Trial t = still_motion(3);
  t.marker_names[13] = "LHEE";
  EXPECT_THAT(error_of([&] { motion_plausibility({t}); }), AllOf(HasSubstr("still"), HasSubstr("LTOE")));
  EXPECT_THROW(motion_plausibility({t}), std::invalid_argument);
}

}  // namespace
}  // namespace motion
