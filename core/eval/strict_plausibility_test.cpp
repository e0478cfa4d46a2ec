// The strict impossible-motion check: a standing person holding a bowl in
// front is possible; a bowl passing through the torso between two samples,
// a hand inside it, a toe under the floor and an arm longer than an arm are not.
#include "core/eval/strict_plausibility.h"

#include <gtest/gtest.h>

#include <string>

#include "core/mocap/naming/markers.h"

namespace motion {
namespace {

enum : int64_t { kLsho = 5, kRsho = 6, kLhnd = 11, kRhnd = 12, kLtoe = 13, kRtoe = 14, kBowl = 15 };

// A person standing upright facing +y, shoulders 0.4 m apart at 1.4 m, waist
// markers around (0, 0, 1.0), hands in front holding the bowl 0.4 m ahead.
Trial standing(int64_t frames) {
  std::vector<std::string> names(kMarkerNames.begin(), kMarkerNames.end());
  Trial t = Trial::empty(names, frames, 10.0);
  const double pose[kMarkerCount][3] = {
      {-0.06, 0.08, 1.68}, {0.06, 0.08, 1.68}, {-0.06, -0.08, 1.68}, {0.06, -0.08, 1.68},  // head
      {0.0, -0.06, 1.45},  {-0.2, 0.0, 1.4},   {0.2, 0.0, 1.4},                            // C7, shoulders
      {-0.12, 0.1, 1.0},   {0.12, 0.1, 1.0},   {-0.05, -0.1, 1.02},  {0.05, -0.1, 1.02},   // waist
      {-0.15, 0.4, 1.1},   {0.15, 0.4, 1.1},                                               // hands
      {-0.1, 0.15, 0.035}, {0.1, 0.15, 0.035},                                             // toes
      {0.0, 0.45, 1.12}};                                                                  // bowl
  for (int64_t f = 0; f < frames; ++f) {
    for (int64_t m = 0; m < kMarkerCount; ++m) {
      for (int a = 0; a < 3; ++a) t.at(f, m, a) = pose[m][a];
    }
  }
  return t;
}

void place(Trial& t, int64_t f, int64_t m, double x, double y, double z) {
  t.at(f, m, 0) = x;
  t.at(f, m, 1) = y;
  t.at(f, m, 2) = z;
}

TEST(StrictPlausibilityTest, StandingWithTheBowlInFrontIsPossible) {
  const MotionFaults f = strict_faults(standing(5));
  EXPECT_FALSE(f.any());
  const StrictPlausibility s = strict_plausibility({standing(5)});
  EXPECT_EQ(s.impossible_rate, 0.0);
  EXPECT_NEAR(s.planted_toe_height_m, 0.035, 1e-12);
}

TEST(StrictPlausibilityTest, ABowlPassingThroughTheTorsoBetweenTwoSamplesIsCaught) {
  Trial t = standing(2);
  place(t, 0, kBowl, 0.0, 0.3, 1.2);   // in front
  place(t, 1, kBowl, 0.0, -0.3, 1.2);  // behind: no sample inside the body
  const MotionFaults f = strict_faults(t);
  EXPECT_TRUE(f.bowl_through_body);
  EXPECT_FALSE(f.hand_through_torso);
  // The same bowl 3 cm short of the box's front (half-depth 0.1 m) is a ball reaching into it.
  Trial near = standing(1);
  place(near, 0, kBowl, 0.0, 0.12, 1.2);
  EXPECT_TRUE(strict_faults(near).bowl_through_body);
  place(near, 0, kBowl, 0.0, 0.14, 1.2);
  EXPECT_FALSE(strict_faults(near).bowl_through_body);
}

TEST(StrictPlausibilityTest, AHandInsideTheTorsoIsCaught) {
  Trial t = standing(3);
  place(t, 2, kRhnd, 0.05, 0.0, 1.2);
  EXPECT_TRUE(strict_faults(t).hand_through_torso);
}

TEST(StrictPlausibilityTest, AToeUnderTheFloorIsCaughtBeyondTheTolerance) {
  Trial t = standing(2);
  place(t, 1, kLtoe, -0.1, 0.15, -0.005);
  EXPECT_FALSE(strict_faults(t).foot_through_floor);
  place(t, 1, kLtoe, -0.1, 0.15, -0.02);
  EXPECT_TRUE(strict_faults(t).foot_through_floor);
}

TEST(StrictPlausibilityTest, AHandFartherThanAnArmIsCaught) {
  // Arm length: 1.2 x 1.62 x 0.4 m = 0.78 m.
  Trial t = standing(2);
  place(t, 1, kLhnd, -0.2, 0.76, 1.4);
  EXPECT_FALSE(strict_faults(t).overreach);
  place(t, 1, kLhnd, -0.2, 0.8, 1.4);
  EXPECT_TRUE(strict_faults(t).overreach);
  const StrictPlausibility s = strict_plausibility({t, standing(2)});
  EXPECT_DOUBLE_EQ(s.overreach, 0.5);
  EXPECT_DOUBLE_EQ(s.impossible_rate, 0.5);
}

TEST(StrictPlausibilityTest, AMotionWithoutTheCanonicalMarkersIsRefused) {
  Trial t = Trial::empty({"LSHO", "RSHO"}, 2, 10.0);
  EXPECT_THROW(strict_faults(t), std::invalid_argument);
}

}  // namespace
}  // namespace motion
