// A character animation (character_animation.h) as a Biovision Hierarchy
// file: the 23 rig bones as joints, each leaf (head, hands, toes, bowl)
// followed by an End Site at its end offset, so importers make every named
// bone a bone of its own. OFFSETs are the rest offsets (metres, Y up).
// root, hips and bowl have 6 channels (Xposition Yposition Zposition
// Zrotation Xrotation Yrotation: their local translation, then rotation),
// every other joint 3 (Zrotation Xrotation Yrotation, zxy_euler.h). One
// MOTION line per frame; Frame Time = 1 / frame rate.
#pragma once

#include <string>

#include "core/animation/character_animation.h"

namespace motion {

std::string write_character_bvh(const CharacterAnimation& animation);

}  // namespace motion
