#include "core/animation/character_markers.h"

#include <array>
#include <string>

#include "core/mocap/naming/markers.h"

namespace motion {
namespace {

using B = HumanoidBone;
using Eigen::Vector3d;

struct Placement {
  B bone;
  Vector3d local;  // in the bone's frame, metres (rig axes)
};

// Marker order of kMarkerNames; hands and BOWL are placed separately.
const std::array<Placement, kMarkerCount>& placements() {
  static const std::array<Placement, kMarkerCount> p = {{
      {B::kHead, {0.05, 0.08, 0.08}},    // LFHD
      {B::kHead, {-0.05, 0.08, 0.08}},   // RFHD
      {B::kHead, {0.05, 0.08, -0.08}},   // LBHD
      {B::kHead, {-0.05, 0.08, -0.08}},  // RBHD
      {B::kNeck, {0, 0, 0}},             // C7
      {B::kLeftUpperArm, {0, 0, 0}},     // LSHO
      {B::kRightUpperArm, {0, 0, 0}},    // RSHO
      {B::kHips, {0.12, 0.08, 0.10}},    // LASI
      {B::kHips, {-0.12, 0.08, 0.10}},   // RASI
      {B::kHips, {0.05, 0.10, -0.10}},   // LPSI
      {B::kHips, {-0.05, 0.10, -0.10}},  // RPSI
      {B::kLeftHand, {0, 0, 0}},         // LHND (rig_hand_marker)
      {B::kRightHand, {0, 0, 0}},        // RHND (rig_hand_marker)
      {B::kLeftToes, {0, 0, 0}},         // LTOE
      {B::kRightToes, {0, 0, 0}},        // RTOE
      {B::kBowl, {0, 0, 0}},             // BOWL
  }};
  return p;
}

Vector3d trial_axes(const Vector3d& rig) { return {rig.x(), -rig.z(), rig.y()}; }

}  // namespace

Trial character_markers(const CharacterAnimation& a) {
  std::vector<std::string> names(kMarkerNames.begin(), kMarkerNames.end());
  Trial t = Trial::empty(names, a.frames, a.frame_rate_hz);
  t.id = "character";
  const int64_t lhnd = t.marker_index("LHND"), rhnd = t.marker_index("RHND");
  for (int64_t f = 0; f < a.frames; ++f) {
    const BoneTransforms w = bone_world_transforms(a, f);
    for (int64_t m = 0; m < t.markers(); ++m) {
      const Placement& p = placements()[static_cast<std::size_t>(m)];
      const BoneTransform& bone = w[bone_index(p.bone)];
      Vector3d at = bone.position + bone.rotation * p.local;
      if (m == lhnd || m == rhnd) at = rig_hand_marker(a.rig, w, m == lhnd ? 0 : 1);
      const Vector3d trial = trial_axes(at);
      for (int axis = 0; axis < 3; ++axis) t.at(f, m, axis) = trial[axis];
    }
  }
  return t;
}

}  // namespace motion
