#include "core/animation/character_pose_solver.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/animation/two_bone_ik.h"

namespace motion {
namespace {

using B = HumanoidBone;
using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr double kDegree = std::numbers::pi / 180.0;
constexpr double kElbowMaxFlexionRad = 150 * kDegree;
constexpr double kKneeMaxFlexionRad = 135 * kDegree;

struct Limb {
  B upper, lower, end;
};
constexpr std::array<Limb, 2> kArms = {
    {{B::kLeftUpperArm, B::kLeftLowerArm, B::kLeftHand}, {B::kRightUpperArm, B::kRightLowerArm, B::kRightHand}}};
constexpr std::array<Limb, 2> kLegs = {
    {{B::kLeftUpperLeg, B::kLeftLowerLeg, B::kLeftFoot}, {B::kRightUpperLeg, B::kRightLowerLeg, B::kRightFoot}}};
constexpr std::array<B, 2> kClavicles = {B::kLeftShoulder, B::kRightShoulder};
constexpr std::array<B, 2> kToes = {B::kLeftToes, B::kRightToes};

// World transforms while the pose is solved.
struct WorldPose {
  std::array<Vector3d, kHumanoidBoneCount> position;
  std::array<Quaterniond, kHumanoidBoneCount> rotation;
  WorldPose() {
    position.fill(Vector3d::Zero());
    rotation.fill(Quaterniond::Identity());
  }
  Vector3d& at(B b) { return position[bone_index(b)]; }
  Quaterniond& turn(B b) { return rotation[bone_index(b)]; }
};

// The turn about +Y by the pelvis's yaw (the heading of its +Z on the floor), w >= 0 as an angle in (-pi, pi]
// gives it: (1 + cos yaw, 0, sin yaw, 0) normalised is (cos yaw/2, 0, sin yaw/2, 0) without a trigonometric
// call; near yaw = pi, where both vanish, the half-angle cosines are taken instead.
Quaterniond heading_of(const Quaterniond& pelvis) {
  const Vector3d forward = pelvis * Vector3d::UnitZ();
  const double n = std::hypot(forward.x(), forward.z());
  if (!(n > 0)) return Quaterniond::Identity();
  const double c = forward.z() / n, s = forward.x() / n;
  if (c > -0.5) return Quaterniond(1 + c, 0, s, 0).normalized();
  return Quaterniond(std::sqrt((1 + c) / 2), 0, std::copysign(std::sqrt((1 - c) / 2), s), 0);
}

// Halfway between two rotations: slerp at 1/2 is the normalised sum of the two (the nearer of +-b).
Quaterniond halfway(const Quaterniond& a, const Quaterniond& b) {
  const double sign = a.dot(b) < 0 ? -1.0 : 1.0;
  return Quaterniond(a.coeffs() + sign * b.coeffs()).normalized();
}

// Places `child` at its rest offset in `parent`'s frame and gives it `rotation` (unit: every rotation here
// is a unit quaternion, the targets' orientations too).
void attach(const HumanoidRig& rig, WorldPose& w, B child, const Quaterniond& rotation) {
  const B parent = static_cast<B>(rig.bone(child).parent);
  w.at(child) = w.at(parent) + w.turn(parent) * rig.bone(child).rest_offset;
  w.turn(child) = rotation;
}

// How far the hips must come down for both ankles to be within reach.
double hip_drop(const HumanoidRig& rig, const Vector3d& hips, const Quaterniond& pelvis,
                const std::array<Vector3d, 2>& ankles) {
  double drop = 0;
  for (std::size_t s = 0; s < 2; ++s) {
    const Vector3d hip_joint = hips + pelvis * rig.bone(kLegs[s].upper).rest_offset;
    const double reach = 0.9999 * (rig.length(kLegs[s].upper) + rig.length(kLegs[s].lower));
    const Vector3d d = ankles[s] - hip_joint;
    const double horizontal2 = d.x() * d.x() + d.z() * d.z();
    if (d.norm() <= reach || horizontal2 >= reach * reach) continue;
    drop = std::max(drop, -d.y() - std::sqrt(reach * reach - horizontal2));
  }
  return drop;
}

// `q` (unit) turned back to at most kClavicleLimitRad about its own axis. Its angle is 2 atan2(|v|, |w|),
// within the limit exactly when |v| cos(limit / 2) <= |w| sin(limit / 2); past it, the turn by the limit
// about the same axis is (cos(limit / 2), sin(limit / 2) axis), with the axis of the nearer of +-q.
Quaterniond clavicle_limited(const Quaterniond& q) {
  static const double cos_half = std::cos(kClavicleLimitRad / 2), sin_half = std::sin(kClavicleLimitRad / 2);
  const double v = q.vec().norm();
  if (v * cos_half <= std::abs(q.w()) * sin_half) return q;
  const Vector3d axis = (q.w() < 0 ? -sin_half : sin_half) / v * q.vec();
  return Quaterniond(cos_half, axis.x(), axis.y(), axis.z());
}

void solve_trunk(const HumanoidRig& rig, const BodyTargets& t, WorldPose& w) {
  attach(rig, w, B::kSpine, halfway(t.pelvis, t.thorax));
  attach(rig, w, B::kChest, t.thorax);
  attach(rig, w, B::kNeck, halfway(t.thorax, t.head));
  attach(rig, w, B::kHead, t.head);
  for (std::size_t s = 0; s < 2; ++s) {
    const B clavicle = kClavicles[s];
    w.at(clavicle) = w.at(B::kChest) + w.turn(B::kChest) * rig.bone(clavicle).rest_offset;
    const Vector3d rest = rig.bone(kArms[s].upper).rest_offset.normalized();
    const Vector3d wanted = w.turn(B::kChest).conjugate() * (t.shoulder[s] - w.at(clavicle));
    const Quaterniond turn = wanted.norm() > 1e-9 ? Quaterniond::FromTwoVectors(rest, wanted) : Quaterniond::Identity();
    w.turn(clavicle) = (w.turn(B::kChest) * clavicle_limited(turn)).normalized();
  }
}

TwoBoneSolver arm_solver(const HumanoidRig& rig, std::size_t s) {
  const Vector3d side = s == 0 ? Vector3d::UnitX() : Vector3d(-Vector3d::UnitX());
  return TwoBoneSolver(
      {rig.length(kArms[s].upper), rig.length(kArms[s].lower), kElbowMaxFlexionRad, side, -Vector3d::UnitZ()});
}

TwoBoneSolver leg_solver(const HumanoidRig& rig, std::size_t s) {
  return TwoBoneSolver({rig.length(kLegs[s].upper), rig.length(kLegs[s].lower), kKneeMaxFlexionRad, -Vector3d::UnitY(),
                        Vector3d::UnitZ()});
}

void solve_arm(const HumanoidRig& rig, const TwoBoneSolver& ik, const BodyTargets& t, std::size_t s, Vector3d& bend,
               WorldPose& w) {
  const Limb& arm = kArms[s];
  attach(rig, w, arm.upper, w.turn(kClavicles[s]));
  const Vector3d shoulder = w.at(arm.upper);
  const Vector3d side = s == 0 ? Vector3d::UnitX() : Vector3d(-Vector3d::UnitX());
  const Vector3d forearm = t.hand[s] - t.elbow[s];
  const Vector3d along = forearm.norm() > 1e-9 ? Vector3d(forearm.normalized()) : Vector3d(w.turn(B::kChest) * side);
  const Vector3d wrist = t.hand[s] - along * (kHandMarkerAlongHand * rig.length(arm.end));
  const TwoBonePose pose = ik.solve(shoulder, wrist, t.elbow[s] - shoulder, bend);
  bend = pose.bend;
  w.turn(arm.upper) = pose.upper;
  attach(rig, w, arm.lower, pose.lower);
  attach(rig, w, arm.end, pose.lower);
}

void solve_leg(const HumanoidRig& rig, const TwoBoneSolver& ik, const BodyTargets& t, std::size_t s,
               const Vector3d& ankle, const Quaterniond& heading, Vector3d& bend, WorldPose& w) {
  const Limb& leg = kLegs[s];
  attach(rig, w, leg.upper, w.turn(B::kHips));
  const Vector3d hip = w.at(leg.upper);
  const TwoBonePose pose = ik.solve(hip, ankle, t.knee[s] - hip, bend);
  bend = pose.bend;
  w.turn(leg.upper) = pose.upper;
  attach(rig, w, leg.lower, pose.lower);
  w.at(leg.end) = pose.end;
  const Vector3d rest = heading * rig.bone(kToes[s]).rest_offset;
  const Vector3d wanted = t.toe[s] - pose.end;
  const Quaterniond aim = wanted.norm() > 1e-9 ? Quaterniond::FromTwoVectors(rest, wanted) : Quaterniond::Identity();
  w.turn(leg.end) = (aim * heading).normalized();
  attach(rig, w, kToes[s], w.turn(leg.end));
}

Vector3d held_bowl(const HumanoidRig& rig, const BodyTargets& t, WorldPose& w) {
  Vector3d pull = Vector3d::Zero();
  double weights = 0;
  for (std::size_t s = 0; s < 2; ++s) {
    const double weight = std::clamp((kHoldingHandM - (t.hand[s] - t.bowl).norm()) / 0.10, 0.0, 1.0);
    const B hand = kArms[s].end;
    const Vector3d marker = w.at(hand) + w.turn(hand) * (kHandMarkerAlongHand * rig.bone(hand).end_offset);
    pull += weight * (marker - t.hand[s]);
    weights += weight;
  }
  return t.bowl + pull / std::max(1.0, weights);
}

}  // namespace

CharacterPoseSolver::CharacterPoseSolver(const HumanoidRig& rig)
    : rig_(rig), arms_{arm_solver(rig, 0), arm_solver(rig, 1)}, legs_{leg_solver(rig, 0), leg_solver(rig, 1)} {}

CharacterPose CharacterPoseSolver::solve(const BodyTargets& t, bool has_bowl) const {
  LimbBends none;
  return solve(t, has_bowl, none);
}

CharacterPose CharacterPoseSolver::solve(const BodyTargets& t, bool has_bowl, LimbBends& bends) const {
  const HumanoidRig& rig = rig_;
  const Quaterniond heading = heading_of(t.pelvis);
  std::array<Vector3d, 2> ankles;
  for (std::size_t s = 0; s < 2; ++s) ankles[s] = t.toe[s] - heading * rig.bone(kToes[s]).rest_offset;
  WorldPose w;
  w.turn(B::kHips) = t.pelvis.normalized();
  w.at(B::kHips) = t.hip_centre - hip_drop(rig, t.hip_centre, w.turn(B::kHips), ankles) * Vector3d::UnitY();
  w.at(B::kRoot) = {w.at(B::kHips).x(), 0, w.at(B::kHips).z()};
  w.turn(B::kRoot) = heading;
  solve_trunk(rig, t, w);
  for (std::size_t s = 0; s < 2; ++s) solve_arm(rig, arms_[s], t, s, bends.arms[s], w);
  for (std::size_t s = 0; s < 2; ++s) solve_leg(rig, legs_[s], t, s, ankles[s], heading, bends.legs[s], w);
  CharacterPose pose;
  for (std::size_t b = 0; b < pose.rotation.size(); ++b) {
    pose.translation[b] = rig.bones[b].rest_offset;
    const int parent = rig.bones[b].parent;
    pose.rotation[b] =
        parent < 0 ? w.rotation[b] : w.rotation[static_cast<std::size_t>(parent)].conjugate() * w.rotation[b];
  }
  pose.translation[bone_index(B::kRoot)] = w.at(B::kRoot);
  pose.translation[bone_index(B::kHips)] = heading.conjugate() * (w.at(B::kHips) - w.at(B::kRoot));
  pose.rotation[bone_index(B::kBowl)] = Quaterniond::Identity();
  if (has_bowl) pose.translation[bone_index(B::kBowl)] = heading.conjugate() * (held_bowl(rig, t, w) - w.at(B::kRoot));
  return pose;
}

CharacterPose solve_character_pose(const HumanoidRig& rig, const BodyTargets& targets, bool has_bowl) {
  return CharacterPoseSolver(rig).solve(targets, has_bowl);
}

}  // namespace motion
