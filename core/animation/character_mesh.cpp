#include "core/animation/character_mesh.h"

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <numbers>

namespace motion {
namespace {

using B = HumanoidBone;
using Eigen::Vector3d;

// Half the thickness of each bone's box, as a fraction of the body height.
double half_thickness(B b) {
  switch (b) {
    case B::kHips:
      return 0.085;
    case B::kSpine:
      return 0.075;
    case B::kChest:
      return 0.085;
    case B::kNeck:
      return 0.03;
    case B::kHead:
      return 0.055;
    case B::kLeftShoulder:
    case B::kRightShoulder:
      return 0.025;
    case B::kLeftUpperArm:
    case B::kRightUpperArm:
      return 0.03;
    case B::kLeftLowerArm:
    case B::kRightLowerArm:
      return 0.024;
    case B::kLeftHand:
    case B::kRightHand:
      return 0.018;
    case B::kLeftUpperLeg:
    case B::kRightUpperLeg:
      return 0.045;
    case B::kLeftLowerLeg:
    case B::kRightLowerLeg:
      return 0.033;
    case B::kLeftFoot:
    case B::kRightFoot:
      return 0.028;
    case B::kLeftToes:
    case B::kRightToes:
      return 0.022;
    default:
      return 0;
  }
}

// Where the bone's box ends: the child along the body (spine for hips, neck for chest), else the end.
Vector3d segment_end(const HumanoidRig& rig, B b) {
  if (b == B::kHips) return rig.rest_position(B::kSpine);
  if (b == B::kChest) return rig.rest_position(B::kNeck);
  for (std::size_t c = bone_index(b) + 1; c < rig.bones.size(); ++c)
    if (rig.bones[c].parent == static_cast<int>(bone_index(b))) return rig.rest_position(c);
  return rig.rest_position(b) + rig.bone(b).end_offset;
}

uint16_t add_vertex(SkinnedMesh& m, const Vector3d& p, uint8_t joint) {
  m.positions.push_back(p.cast<float>());
  m.joints.push_back(joint);
  return static_cast<uint16_t>(m.positions.size() - 1);
}

void add_triangle(SkinnedMesh& m, uint16_t a, uint16_t b, uint16_t c) { m.indices.insert(m.indices.end(), {a, b, c}); }

// A box around the segment from `a` to `b`, `half` wide on both sides.
void add_box(SkinnedMesh& m, const Vector3d& a, const Vector3d& b, double half, uint8_t joint) {
  const Vector3d u = (b - a).normalized();
  const Vector3d v = (std::abs(u.y()) > 0.9 ? Vector3d::UnitZ() : Vector3d::UnitY()).cross(u).normalized() * half;
  const Vector3d w = u.cross(v).normalized() * half;
  // Corner i: bit 0 the end (a or b), bit 1 the side along v, bit 2 along w.
  std::array<uint16_t, 8> c{};
  for (int i = 0; i < 8; ++i)
    c[static_cast<std::size_t>(i)] =
        add_vertex(m, ((i & 1) ? b : a) + ((i & 2) ? v : Vector3d(-v)) + ((i & 4) ? w : Vector3d(-w)), joint);
  // The six faces, each as two triangles counter-clockwise seen from outside (u, v, w right-handed).
  constexpr std::array<std::array<int, 4>, 6> kFaces = {{
      {0, 4, 6, 2},  // at a (normal -u)
      {1, 3, 7, 5},  // at b (+u)
      {0, 1, 5, 4},  // -v
      {2, 6, 7, 3},  // +v
      {0, 2, 3, 1},  // -w
      {4, 5, 7, 6},  // +w
  }};
  for (const auto& f : kFaces) {
    const auto at = [&](int k) { return c[static_cast<std::size_t>(f[static_cast<std::size_t>(k)])]; };
    add_triangle(m, at(0), at(1), at(2));
    add_triangle(m, at(0), at(2), at(3));
  }
}

}  // namespace

SkinnedMesh character_body_mesh(const HumanoidRig& rig) {
  SkinnedMesh m;
  for (std::size_t i = 0; i < rig.bones.size(); ++i) {
    const auto b = static_cast<B>(i);
    const double half = half_thickness(b) * rig.body_height_m;
    if (half <= 0) continue;
    add_box(m, rig.rest_position(b), segment_end(rig, b), half, static_cast<uint8_t>(i));
  }
  return m;
}

SkinnedMesh character_bowl_mesh(const HumanoidRig& rig) {
  SkinnedMesh m;
  const Vector3d rim = rig.rest_position(B::kBowl);
  const auto joint = static_cast<uint8_t>(bone_index(B::kBowl));
  constexpr int kSides = 8;
  std::array<uint16_t, kSides> top{}, bottom{};
  for (int k = 0; k < kSides; ++k) {
    const double a = 2 * std::numbers::pi * k / kSides;
    const Vector3d out(std::cos(a), 0, -std::sin(a));  // counter-clockwise about +Y
    top[static_cast<std::size_t>(k)] = add_vertex(m, rim + kBowlMeshRadiusM * out, joint);
    bottom[static_cast<std::size_t>(k)] =
        add_vertex(m, rim + 0.6 * kBowlMeshRadiusM * out - kBowlMeshDepthM * Vector3d::UnitY(), joint);
  }
  const uint16_t centre = add_vertex(m, rim - kBowlMeshDepthM * Vector3d::UnitY(), joint);
  for (std::size_t k = 0; k < kSides; ++k) {
    const std::size_t n = (k + 1) % kSides;
    add_triangle(m, bottom[k], bottom[n], top[n]);  // the side, facing out
    add_triangle(m, bottom[k], top[n], top[k]);
    add_triangle(m, centre, bottom[n], bottom[k]);  // the bottom, facing down
  }
  return m;
}

}  // namespace motion
