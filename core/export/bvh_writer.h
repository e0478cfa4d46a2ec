// Biovision Hierarchy (BVH) motion files of an animation rig
// (animation_rig.h), as Blender, MotionBuilder and most retargeting tools
// read them:
//   HIERARCHY: the rig's joints with their rest OFFSETs (metres, Y up); the
//     root has 6 channels (Xposition Yposition Zposition Zrotation Xrotation
//     Yrotation), the other joints 3 (Zrotation Xrotation Yrotation); end
//     joints are End Sites.
//   MOTION: one line per frame, Frame Time = 1 / frame rate; rotations in
//     degrees, intrinsic Z then X then Y (the joint's rotation matrix is
//     Rz * Rx * Ry), each angle kept continuous over the frames (no jumps
//     of 360 degrees).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

#include "core/export/animation_rig.h"

namespace motion {

// Angles (z, x, y) in degrees with q = Rz(z) * Rx(x) * Ry(y), x in [-90, 90].
Eigen::Vector3d zxy_euler_degrees(const Eigen::Quaterniond& q);

std::string write_bvh(const AnimationRig& rig);
// Atomic write (core/io/atomic_file.h).
void write_bvh_file(const std::string& path, const AnimationRig& rig);

}  // namespace motion
