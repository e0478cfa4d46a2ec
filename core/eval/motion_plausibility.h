// How plausible motions are as bodies, measured on their marker trajectories
// in metres (canonical marker names, any order; each trial at its own frame
// rate):
//   rigid distances: the standard deviation over time of each distance that
//     is rigid on a real body - the 6 pairs of head markers, shoulder width
//     (LSHO-RSHO), the 6 pairs of waist markers - averaged per group;
//   bowl-hand: distance from BOWL to the nearer hand marker, averaged over
//     the frames where the bowl moves faster than 0.15 m/s (the motion
//     window's start speed);
//   foot sliding: horizontal speed of a toe marker while it is planted (its
//     height within kPlantedHeight of that toe's lowest point in the motion,
//     at both ends of a frame step), averaged over planted steps of both feet.
// The same figures serve generated motions, real ones and an animated
// character's markers.
#pragma once

#include <cstdint>
#include <vector>

#include "core/mocap/trial.h"

namespace motion {

inline constexpr double kPlantedHeight = 0.02;  // metres above the toe's lowest point

struct MotionPlausibility {
  int64_t motions = 0;
  double head_rigid_std_m = 0;
  double shoulder_rigid_std_m = 0;
  double waist_rigid_std_m = 0;
  double bowl_hand_distance_m = 0;  // NaN when the bowl never moves
  double foot_sliding_mps = 0;      // 0 when no toe is ever planted
};
// Over motions, each with its frame rate; every figure is 0 for no motions.
// Throws std::invalid_argument naming the trial for a missing marker.
MotionPlausibility motion_plausibility(const std::vector<Trial>& motions);

}  // namespace motion
