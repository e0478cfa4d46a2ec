// A character animation (character_animation.h) as a glTF 2.0 binary (.glb)
// that importers open as an armature that plays:
//   nodes     one per rig bone (named as the bone, at its rest offset, no
//             rest rotation), under the scene's root node `root`; and a
//             node `body` with the skinned mesh
//   skin      the 23 bones as joints (skeleton `root`), inverse bind
//             matrices of the rest pose
//   mesh      `character`: the body (character_mesh.h, material `body`)
//             and the bowl on the bowl bone (material `bowl`), each vertex
//             bound to one bone with weight 1; no normals (readers compute
//             flat ones, as glTF specifies)
//   animation `motion`: a rotation channel per bone that turns (bones whose
//             rotation stays the identity, as hands and toes relative to
//             their parents, have none), a translation channel for root,
//             hips and bowl; keys at frame / rate seconds, LINEAR
// The JSON and the binary chunk are written here with nlohmann-json rather
// than with Assimp's glTF exporter: the server writes these files too, and
// it does not link Assimp (and its draco, minizip and zlib); one writer
// serves the server, motion-lab and motionctl. The format needs no more
// than the accessors, buffer views and chunks below, and every file passes
// the Khronos glTF validator (tests/exchange/character_exchange.sh).
#pragma once

#include <string>

#include "core/animation/character_animation.h"

namespace motion {

// The file's bytes. Throws std::invalid_argument for an animation without frames.
std::string write_character_glb(const CharacterAnimation& animation);

}  // namespace motion
