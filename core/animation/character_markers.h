// The canonical 16 markers (core/mocap/naming/markers.h) as a character animation
// places them, in trial axes (z up: trial (x, y, z) = rig (X, -Z, Y)), so the
// measures of marker motions (core/eval/motion_plausibility.h) read the
// character: LHND and RHND at the rig's hand marker points
// (rig_hand_marker), LTOE and RTOE at the toes bones' heads, BOWL at the
// bowl bone's head; the head markers at fixed points of the head bone, C7 at
// the neck bone's head, LSHO and RSHO at the upper arms' heads, the waist
// markers at fixed points of the hips bone.
#pragma once

#include "core/animation/character_animation.h"
#include "core/mocap/trial.h"

namespace motion {

Trial character_markers(const CharacterAnimation& animation);

}  // namespace motion
