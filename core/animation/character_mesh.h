// A simple skinned body for the humanoid rig (humanoid_rig.h), in the rest
// pose: one box per body bone (8 corners, 12 triangles), from the bone's
// head to its child's (or its end), each vertex bound to that bone alone;
// and the bowl, an eight-sided cup below the bowl bone's head (the rim
// marker), bound to the bowl bone. Box sizes are fractions of the body
// height (character_mesh.cpp). No normals: glTF readers compute flat ones.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/animation/humanoid_rig.h"

namespace motion {

struct SkinnedMesh {
  std::vector<Eigen::Vector3f> positions;  // rest pose, metres, Y up
  std::vector<uint8_t> joints;             // one bone index per vertex
  std::vector<uint16_t> indices;           // triangles, counter-clockwise seen from outside
};

SkinnedMesh character_body_mesh(const HumanoidRig& rig);
SkinnedMesh character_bowl_mesh(const HumanoidRig& rig);

inline constexpr double kBowlMeshRadiusM = 0.09;
inline constexpr double kBowlMeshDepthM = 0.07;

}  // namespace motion
