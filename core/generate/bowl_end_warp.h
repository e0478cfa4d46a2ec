// Puts the bowl where the scene asks: a displacement of the generated
// motion's end effectors (motion warping, after Witkin and Popovic 1995,
// "Motion Warping"), for a generator with scene inputs whose model has it on
// (GeneratorModel::bowl_end_warp).
//
// The generator's own end error (the bowl's last sample against the
// requested end, horizontal, in the person's start frame) is e. The BOWL
// marker and both hand markers (LHND, RHND) are moved, horizontally, by
//   d(t) = s(t) e_lab,   s(t) = (the bowl's horizontal path length up to
//                               frame t) / (its whole path length)
// with e_lab e turned into the lab frame by the pelvis heading at the first
// frame. While the bowl stands on a table s does not change, so it does not
// slide there; it moves by e as it is carried, in step with the carry, and
// ends where it was asked. The hands move with it, so the grip is kept, and
// the body is left as it is: its rigid groups and feet are untouched. A bowl
// that never moves (path under 1 mm) is moved evenly over the frames.
// Heights are not changed: the request does not say how tall the bowl is.
#pragma once

#include "core/generate/scene_condition.h"
#include "core/mocap/sampling.h"

namespace motion {

// Warps `motion` (T >= 2 frames x 48, metres) so that its bowl ends at
// `requested`'s bowl_end_x_m, bowl_end_y_m; returns |e| (metres). Throws
// std::invalid_argument for other shapes.
double warp_bowl_end(FeatureMatrix& motion, const SceneValues& requested);

}  // namespace motion
