// A strict impossible-motion check of marker trajectories (evaluation v2),
// stricter than plausibility()'s bowl-in-torso test
// (generator_metrics.h). A motion is impossible when, at a frame or at any of
// kSubsteps linear in-between positions of two frames (so a fast pass
// between samples is caught):
//   bowl through the body  a ball of kBowlBallRadius about the BOWL marker
//                          reaches into the torso box;
//   hand through the torso a hand marker (LHND, RHND) inside the torso box;
//   foot through the floor a toe marker more than kFloorTolerance below the
//                          floor (z = 0, the corpus's frame);
//   overreach              a hand farther from its shoulder marker than the
//                          arm is long: kArmToShoulderWidth x the motion's
//                          mean shoulder width (LSHO-RSHO), plus 20 % (people's
//                          proportions differ: at 10 % the check flagged 3 % of
//                          the real motions of the default corpus's held-out people).
// The torso box is torso_box.h's (the same as plausibility()'s).
// The bowl's ball: the smallest bowl of the study (S) is 12.2 cm across and
// 6.1 cm high; a ball of 3 cm about a point of its rim lies within the space
// the bowl itself takes, whichever way it is held.
// Arm length: shoulder to the back-of-hand marker with the arm straight is
// 0.372 of stature, the shoulder width 0.23 (core/sim/participant.h, after
// Winter's segment proportions), so an arm is 1.62 shoulder widths.
#pragma once

#include <cstdint>
#include <vector>

#include "core/mocap/trial.h"

namespace motion {

inline constexpr int kSubsteps = 4;
inline constexpr double kBowlBallRadius = 0.03;
inline constexpr double kFloorTolerance = 0.01;
inline constexpr double kArmToShoulderWidth = 1.62;
inline constexpr double kReachTolerance = 1.2;

struct StrictPlausibility {
  int64_t motions = 0;
  // Share of motions with each fault, and with any of them.
  double bowl_through_body = 0, hand_through_torso = 0, foot_through_floor = 0, overreach = 0;
  double impossible_rate = 0;
  // Mean toe height over planted frame steps (as the foot sliding of
  // core/eval/motion_plausibility.h defines them), metres above the floor.
  double planted_toe_height_m = 0;
};

// What is wrong with one motion (canonical marker names, any order).
struct MotionFaults {
  bool bowl_through_body = false, hand_through_torso = false, foot_through_floor = false, overreach = false;
  bool any() const { return bowl_through_body || hand_through_torso || foot_through_floor || overreach; }
};
MotionFaults strict_faults(const Trial& motion);

// First frame at which marker `name` lies inside the torso box, or -1
// (plausibility()'s bowl-in-torso test, generator_metrics.h).
int64_t first_frame_inside_torso(const Trial& motion, const char* name);

StrictPlausibility strict_plausibility(const std::vector<Trial>& motions);

}  // namespace motion
