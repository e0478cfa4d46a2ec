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

void add_quad(SkinnedMesh& m, const std::array<Vector3d, 4>& corners, const Vector3d& normal, uint8_t joint) {
  const auto first = static_cast<uint32_t>(m.positions.size());
  for (const Vector3d& c : corners) {
    m.positions.push_back(c.cast<float>());
    m.normals.push_back(normal.normalized().cast<float>());
    m.joints.push_back(joint);
  }
  for (const uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) m.indices.push_back(first + i);
}

void add_triangle(SkinnedMesh& m, const std::array<Vector3d, 3>& corners, const Vector3d& normal, uint8_t joint) {
  const auto first = static_cast<uint32_t>(m.positions.size());
  for (const Vector3d& c : corners) {
    m.positions.push_back(c.cast<float>());
    m.normals.push_back(normal.normalized().cast<float>());
    m.joints.push_back(joint);
  }
  for (const uint32_t i : {0u, 1u, 2u}) m.indices.push_back(first + i);
}

// A box around the segment from `a` to `b`, `half` wide on both sides.
void add_box(SkinnedMesh& m, const Vector3d& a, const Vector3d& b, double half, uint8_t joint) {
  const Vector3d u = (b - a).normalized();
  const Vector3d v = (std::abs(u.y()) > 0.9 ? Vector3d::UnitZ() : Vector3d::UnitY()).cross(u).normalized() * half;
  const Vector3d w = u.cross(v).normalized() * half;
  const Vector3d c = 0.5 * (a + b), l = 0.5 * (b - a);
  const std::array<Vector3d, 3> axes = {l, v, w};
  for (int i = 0; i < 3; ++i) {
    const Vector3d& n = axes[static_cast<std::size_t>(i)];
    const Vector3d& s = axes[static_cast<std::size_t>((i + 1) % 3)];
    const Vector3d& t = axes[static_cast<std::size_t>((i + 2) % 3)];
    for (const double sign : {1.0, -1.0}) {
      const Vector3d f = c + sign * n, ss = sign * s;  // corners counter-clockwise seen from outside
      add_quad(m, {f - ss - t, f + ss - t, f + ss + t, f - ss + t}, sign * n, joint);
    }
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
  const auto corner = [&](int k, double depth, double radius) {
    const double a = 2 * std::numbers::pi * k / kSides;
    return Vector3d(rim.x() + radius * std::cos(a), rim.y() - depth, rim.z() - radius * std::sin(a));
  };
  for (int k = 0; k < kSides; ++k) {
    const double mid = 2 * std::numbers::pi * (k + 0.5) / kSides;
    const Vector3d out(std::cos(mid), -0.3, -std::sin(mid));
    add_quad(
        m,
        {corner(k, kBowlMeshDepthM, 0.6 * kBowlMeshRadiusM), corner(k + 1, kBowlMeshDepthM, 0.6 * kBowlMeshRadiusM),
         corner(k + 1, 0, kBowlMeshRadiusM), corner(k, 0, kBowlMeshRadiusM)},
        out, joint);
    // The bottom: a triangle fan from the centre, facing down.
    const Vector3d centre(rim.x(), rim.y() - kBowlMeshDepthM, rim.z());
    add_triangle(m,
                 {centre, corner(k + 1, kBowlMeshDepthM, 0.6 * kBowlMeshRadiusM),
                  corner(k, kBowlMeshDepthM, 0.6 * kBowlMeshRadiusM)},
                 -Vector3d::UnitY(), joint);
  }
  return m;
}

}  // namespace motion
