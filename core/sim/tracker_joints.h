// The joint centres a body tracker estimates, from the simulator's body
// model (body_kinematics.h) rather than from its skin markers: what Kinect
// v2 (25 joints) and MediaPipe's BlazePose (33 landmarks) would report of a
// simulated participant if they were exact. The tracker's errors are added
// by tracker_trial.h.
//
// Where each point comes from (H the stature; segment lengths after Winter,
// Biomechanics and Motor Control of Human Movement, 4th ed., 2009, table 4.1):
//   hips       the hip joint centres, 36 % of the ASIS distance either side
//              of the pelvis origin (Bell et al. 1990, J Biomech 23(6):617)
//   knees      on the thigh (0.245 H) and shank (0.246 H) from hip to ankle,
//              bent forward; elbows on the upper arm (0.186 H) and forearm
//              (0.146 H) from the shoulder towards the hand, bent down and back
//   ankles     0.039 H above the planted or swinging foot's floor point;
//              heels behind them, the foot points on the toe markers' line
//   spine      base at the pelvis origin, mid halfway up the trunk, shoulder
//              level between the shoulders; neck at the head-on-neck joint
//   head/face  the head's centre, and nose, eyes, ears and mouth corners at
//              fixed offsets in the head's frame
//   hands      wrist on the forearm, hand (palm) centre, finger tip, thumb,
//              index and pinky knuckles along it
//   BOWL       the bowl's centre (a detector's box centre), not its rim marker
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/mocap/naming/point_sets.h"
#include "core/sim/body_kinematics.h"

namespace motion::sim {

// The set's points at time t, in point_set_names(set) order (BOWL last), lab
// frame, metres. Throws std::invalid_argument for PointSet::kMarkers.
std::vector<Eigen::Vector3d> tracker_joints(const BodyKinematics& body, const Participant& participant,
                                            const TrialPlan& plan, PointSet set, double t);

}  // namespace motion::sim
