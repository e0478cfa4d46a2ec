// The kinematic body model: marker positions of a planned trial at any time.
//
// Segments (all rigid, x forward, y left, z up in their own frames):
//  - pelvis: origin at hip-joint height above the pivot (pivot(t)), yaw pelvis_yaw(t),
//    anterior tilt 0.3 x trunk flexion (lumbo-pelvic rhythm), shifted back and
//    down a little as the trunk flexes (the hips move back to keep the centre
//    of mass over the feet, the knees bend), swaying by a few mm in quiet
//    standing and shifting its weight over the stance foot during a step.
//    Markers LASI RASI LPSI RPSI.
//  - trunk: rotates about the lumbar joint with yaw trunk_yaw(t), flexion
//    flexion(t) and a lateral lean away from a one-handed load.
//    Markers LSHO RSHO C7. The acromion markers shift on the skin (soft
//    tissue): up and inwards by up to soft_tissue_m as the arm is raised.
//  - head: on the neck joint at the top of the trunk, yaw leading the trunk
//    towards where the person looks next, pitch looking down at the bowl.
//    Markers LFHD RFHD LBHD RBHD.
//  - hands: at rest they hang beside the thighs (following the shoulders,
//    swinging a little with the steps);
//    when holding they are fixed points of the bowl frame (on the rim, the
//    back of the hand above it); in between they move with a beta-bell
//    profile from one to the other (both may be moving) along a path bowed
//    upwards. Markers LHND RHND.
//  - feet: planted (exactly still) or swinging in a step. Markers LTOE RTOE.
//  - bowl: rigid, its pose follows the lift / carry / place profiles about
//    the pivot (moving from the start pivot to the end pivot with the carry
//    when the participant walks), its height from the first table's to the
//    second's; level on the tables, tilted during the carry. Marker BOWL.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "core/mocap/naming/markers.h"
#include "core/sim/participant.h"
#include "core/sim/trial_plan.h"

namespace motion::sim {

using MarkerFrame = std::array<Eigen::Vector3d, kMarkerCount>;

struct RigidPose {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d apply(const Eigen::Vector3d& local) const { return origin + rotation * local; }
};

class BodyKinematics {
 public:
  // Keeps references: participant and plan must outlive it (the plan holds
  // everything about the trial's condition the body needs).
  BodyKinematics(const Participant& participant, const TrialPlan& plan);

  MarkerFrame markers(double t) const;

  RigidPose bowl(double t) const;
  // Where hand h's marker is while it holds the bowl at time t.
  Eigen::Vector3d grasp_point(Hand h, double t) const;
  bool holds(Hand h, double t) const;
  Eigen::Vector3d hand(Hand h, double t) const;
  Eigen::Vector3d rest_hand(Hand h, double t) const;

  // Where the participant stands at time t: the pivot, moving to the end
  // pivot with the pelvis during the carry when the scene has a walk.
  Eigen::Vector2d pivot(double t) const;
  double trunk_yaw(double t) const;
  double pelvis_yaw(double t) const;
  double flexion(double t) const;  // trunk flexion (rad)
  RigidPose pelvis(double t, double flexion) const;
  RigidPose trunk(double t, double flexion) const;  // origin at the lumbar joint
  RigidPose head(double t, double flexion) const;   // origin at the head-on-neck joint
  Eigen::Vector3d shoulder(Hand h, double t, double flexion) const;
  Eigen::Vector3d shoulder(Hand h, double t) const { return shoulder(h, t, flexion(t)); }
  // Foot position on the floor (ankle centre) and yaw; planted unless inside a step.
  void foot(int f, double t, Eigen::Vector2d& position, double& yaw, double& lift) const;
  Eigen::Vector3d toe(int f, double t) const;

  // The least trunk flexion (rad, 0 ... 60 deg) with which a hand marker at
  // `target` is within `fraction` of the arm's reach from the shoulder at time t.
  double required_flexion(Hand h, double t, const Eigen::Vector3d& target, double fraction = 0.96) const;
  bool within_reach(Hand h, double t, const Eigen::Vector3d& target, double flexion, double fraction = 0.96) const;

 private:
  Eigen::Vector3d bowl_local_grasp(Hand h) const;
  Eigen::Vector2d sway(double t) const;

  const Participant& p_;
  const TrialPlan& plan_;
};

}  // namespace motion::sim
