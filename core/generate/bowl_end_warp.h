// Puts the bowl where the scene asks: a displacement of the generated
// motion (motion warping, after Witkin and Popovic 1995, "Motion Warping"),
// for a generator with scene inputs whose model has it on
// (GeneratorModel::bowl_end_warp).
//
// The generator's own end error (the bowl's last sample against the
// requested end, horizontal, in the person's start frame) is e; e_lab is e
// turned into the lab frame by the pelvis heading at the first frame. With
//   s(t) = (the bowl's horizontal path length up to frame t) / (its whole path)
// the BOWL marker and both hand markers (LHND, RHND) move by s(t) e_lab, and
// the rest of the body by beta s(t) e_lab. While the bowl stands on a table s
// does not change, so it does not slide there; it moves by e as it is
// carried, in step with the carry, and ends where it was asked, and the hands
// keep their grip. beta is the smallest share (in steps of 1/40) that keeps,
// in every frame, each hand within its reach of its shoulder marker (LSHO,
// RSHO; or within the distance the motion already had, where that is
// farther) and the hands and the bowl's ball no deeper in the torso box
// (torso_box.h, strict_plausibility.h's ball) than generated: 0 when the
// arms can take the whole displacement, so the body, its rigid groups and
// its feet stay as generated; otherwise the body steps along by the rest. A bowl that never moves (path under 1 mm) is
// moved evenly over the frames. Heights are not changed: the request does not say how tall the bowl is.
#pragma once

#include <array>
#include <optional>

#include "core/generate/scene_condition.h"
#include "core/mocap/preprocessing/sampling.h"

namespace motion {

struct BowlEndWarp {
  double error_m = 0;     // |e|
  double body_share = 0;  // beta
};

// Warps `motion` (T >= 2 frames x 48, metres) so that its bowl ends at
// `requested`'s bowl_end_x_m, bowl_end_y_m. `reach_m`: the longest
// hand-to-shoulder distance of LHND and RHND (none: the arms take it all).
// Throws std::invalid_argument for other shapes.
BowlEndWarp warp_bowl_end(FeatureMatrix& motion, const SceneValues& requested,
                          const std::optional<std::array<double, 2>>& reach_m = std::nullopt);

}  // namespace motion
