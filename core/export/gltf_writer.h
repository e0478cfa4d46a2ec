// glTF 2.0 binary (.glb) files of an animation rig (animation_rig.h),
// written by Assimp's "glb2" exporter: a node per rig joint under a root
// node named "motion", each at its rest offset (metres, Y up as glTF
// wants), and one animation "motion" with a key per frame: the pelvis's
// translation, and every joint's rotation (quaternion) but the end joints'
// (hands, toes, head top: fixed nodes). Times are frame / rate seconds. No
// mesh, no skin: importers show the joints as a node tree (Blender: empties).
#pragma once

#include <string>

#include "core/export/animation_rig.h"

namespace motion {

// The file's bytes. Throws std::runtime_error with Assimp's message if it fails.
std::string write_glb(const AnimationRig& rig);
// Atomic write (core/io/atomic_file.h).
void write_glb_file(const std::string& path, const AnimationRig& rig);

}  // namespace motion
