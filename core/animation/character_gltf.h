// A character animation (character_animation.h) as a glTF 2.0 binary (.glb)
// that importers open as an armature that plays:
//   nodes     one per rig bone (named as the bone, at its rest offset, no
//             rest rotation), under the scene's root node `root`; and a
//             node `body` with the skinned mesh
//   skin      the 23 bones as joints (skeleton `root`), inverse bind
//             matrices of the rest pose
//   mesh      `character`: the body (character_mesh.h, material `body`)
//             and the bowl on the bowl bone (material `bowl`), each vertex
//             bound to one bone with weight 1
//   animation `motion`: per bone a rotation channel, for root, hips and
//             bowl a translation channel, keys at frame / rate seconds,
//             LINEAR interpolation
// The JSON and the binary chunk are written here with nlohmann-json rather
// than with Assimp's glTF exporter (core/export/), so that the server,
// which does not link Assimp, writes the same files as motion-lab and
// motionctl, and because the exporter writes a skin only from mesh bones
// with their offset matrices, which this rig would have to fake per vertex
// group.
#pragma once

#include <string>

#include "core/animation/character_animation.h"

namespace motion {

// The file's bytes. Throws std::invalid_argument for an animation without frames.
std::string write_character_glb(const CharacterAnimation& animation);

}  // namespace motion
