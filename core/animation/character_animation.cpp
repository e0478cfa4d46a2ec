#include "core/animation/character_animation.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/mocap/preprocessing/gap_filling.h"
#include "core/mocap/skeleton/skeleton.h"

namespace motion {
namespace {

using B = HumanoidBone;

void check_options(const Trial& trial, const CharacterAnimationOptions& o) {
  if (!std::isfinite(o.frame_rate_hz) || o.frame_rate_hz <= 0 || o.frame_rate_hz > kMaxCharacterRateHz) {
    throw std::invalid_argument("frame_rate_hz: must be in (0, 1000] Hz");
  }
  if (!std::isfinite(trial.frame_rate_hz) || trial.frame_rate_hz <= 0) {
    throw std::invalid_argument("character animation: the motion's frame rate must be > 0");
  }
  if (trial.frames < 1) throw std::invalid_argument("character animation: the motion has no frame");
}

// The toe targets moved onto the rig's floor (each toe's lowest point at its
// rest height), then locked where planted.
FootContacts ground_and_lock_toes(const HumanoidRig& rig, std::vector<BodyTargets>& frames, double rate_hz) {
  ToeTrack toes;
  for (const BodyTargets& t : frames) toes.push_back(t.toe);
  const std::array<B, 2> toe_bones = {B::kLeftToes, B::kRightToes};
  for (std::size_t s = 0; s < 2; ++s) {
    double lowest = toes.front()[s].y();
    for (const auto& t : toes) lowest = std::min(lowest, t[s].y());
    const double shift = rig.rest_position(toe_bones[s]).y() - lowest;
    for (auto& t : toes) t[s].y() += shift;
  }
  const FootContacts contacts = detect_foot_contacts(toes);
  lock_planted_toes(toes, contacts, rate_hz);
  for (std::size_t f = 0; f < frames.size(); ++f) frames[f].toe = toes[f];
  return contacts;
}

// Each bone's rotation on the hemisphere of its previous frame's (q and -q are one rotation): the keys
// interpolate the short way in players that interpolate components (Blender's curves) as in those that
// slerp.
void keep_rotations_continuous(std::vector<CharacterPose>& poses) {
  for (std::size_t f = 1; f < poses.size(); ++f) {
    for (std::size_t b = 0; b < poses[f].rotation.size(); ++b) {
      Eigen::Quaterniond& q = poses[f].rotation[b];
      if (poses[f - 1].rotation[b].dot(q) < 0) q.coeffs() = -q.coeffs();
    }
  }
}

}  // namespace

BoneTransforms bone_world_transforms(const CharacterAnimation& a, int64_t frame) {
  if (frame < 0 || frame >= a.frames) throw std::out_of_range("bone_world_transforms: frame out of range");
  const CharacterPose& pose = a.poses[static_cast<std::size_t>(frame)];
  BoneTransforms world;
  for (std::size_t b = 0; b < world.size(); ++b) {
    const int parent = a.rig.bones[b].parent;
    if (parent < 0) {
      world[b] = {pose.translation[b], pose.rotation[b]};
      continue;
    }
    const BoneTransform& p = world[static_cast<std::size_t>(parent)];
    world[b] = {p.position + p.rotation * pose.translation[b], (p.rotation * pose.rotation[b]).normalized()};
  }
  return world;
}

Eigen::Vector3d rig_hand_marker(const HumanoidRig& rig, const BoneTransforms& world, int side) {
  const B hand = side == 0 ? B::kLeftHand : B::kRightHand;
  const BoneTransform& h = world[bone_index(hand)];
  return h.position + h.rotation * (kHandMarkerAlongHand * rig.bone(hand).end_offset);
}

CharacterAnimation animate_character(const Trial& trial, const CharacterAnimationOptions& o) {
  check_options(trial, o);
  CharacterAnimation a;
  a.rig = make_humanoid_rig(o.body_height_m);
  a.frame_rate_hz = o.frame_rate_hz;
  a.root_motion = o.root_motion;
  const Skeleton skeleton = fit_skeleton(trial);
  Trial filled = trial;
  GapFillOptions linear;
  linear.method = GapMethod::kLinear;
  fill_gaps(filled, linear);
  const double rig_leg = a.rig.length(B::kLeftUpperLeg) + a.rig.length(B::kLeftLowerLeg);
  const BodyTargetTrack track = body_targets(skeleton, filled, rig_leg);
  a.scale = track.scale;
  a.has_bowl = track.has_bowl;
  a.frames = resampled_frame_count(track, o.frame_rate_hz);
  a.targets = resample_body_targets(track, o.frame_rate_hz, a.frames);
  a.contacts = ground_and_lock_toes(a.rig, a.targets, o.frame_rate_hz);
  a.poses.reserve(a.targets.size());
  const CharacterPoseSolver solver(a.rig);
  LimbBends bends;
  for (const BodyTargets& t : a.targets) {
    CharacterPose pose = solver.solve(t, a.has_bowl, bends);
    if (o.root_motion == RootMotion::kInPlace) {
      pose.translation[bone_index(B::kRoot)].setZero();
      pose.rotation[bone_index(B::kRoot)].setIdentity();
    }
    a.poses.push_back(pose);
  }
  keep_rotations_continuous(a.poses);
  return a;
}

}  // namespace motion
