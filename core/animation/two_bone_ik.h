// Two-bone inverse kinematics with a hinge joint limit (an arm: upper arm
// and forearm; a leg: thigh and shank). The chain starts at `start`, its end
// is aimed at `target`, and the middle joint (elbow, knee) bends towards
// `pole` in the plane of start, target and pole. The hinge bends between 0
// (straight; it never bends the other way) and max_flexion_rad: a target
// beyond reach leaves the chain straight towards it, a target nearer than
// the limit allows leaves the end short of it.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace motion {

struct TwoBoneChain {
  double upper_length = 0, lower_length = 0;
  double max_flexion_rad = 0;
  // The rest pose: both bones along rest_direction, the middle joint's bend
  // towards rest_pole (orthogonal to rest_direction).
  Eigen::Vector3d rest_direction = Eigen::Vector3d::UnitX();
  Eigen::Vector3d rest_pole = -Eigen::Vector3d::UnitZ();
};

struct TwoBonePose {
  Eigen::Vector3d middle, end;  // world positions of the middle joint and the chain's end
  double flexion_rad = 0;       // the hinge's bend, 0 = straight
  Eigen::Vector3d bend;         // unit, orthogonal to start-end: the side the middle joint bends to
  // World rotations of the two bones from the rest pose: each turns the rest
  // direction onto its bone and the rest bend plane onto the solved one.
  Eigen::Quaterniond upper, lower;
};

inline constexpr double kPreviousBendBlendM = 0.03;

// A chain's solver: what depends on the chain alone is worked out once, so
// a chain solved every frame pays only for the frame's targets.
class TwoBoneSolver {
 public:
  // Throws std::invalid_argument for non-positive lengths or a limit outside (0, pi).
  explicit TwoBoneSolver(const TwoBoneChain& chain);
  TwoBonePose solve(const Eigen::Vector3d& start, const Eigen::Vector3d& target, const Eigen::Vector3d& pole) const;
  // The same with the pole's offset from the start-target line (pole minus its part along the line) plus
  // kPreviousBendBlendM of the previous frame's `bend` (unit, or zero for none): a middle joint measured
  // almost on the line (a nearly straight limb, whose bend side the measurement's noise decides) keeps
  // bending the way it did instead of turning the chain about the line.
  TwoBonePose solve(const Eigen::Vector3d& start, const Eigen::Vector3d& target, const Eigen::Vector3d& pole,
                    const Eigen::Vector3d& previous_bend) const;

 private:
  TwoBoneChain chain_;
  double nearest_reach_ = 0;  // start to end with the hinge at its limit
  Eigen::Vector3d rest_direction_, rest_pole_;
  Eigen::Matrix3d rest_frame_transposed_;
};

// TwoBoneSolver(chain).solve(start, target, pole).
TwoBonePose solve_two_bone(const TwoBoneChain& chain, const Eigen::Vector3d& start, const Eigen::Vector3d& target,
                           const Eigen::Vector3d& pole);

}  // namespace motion
