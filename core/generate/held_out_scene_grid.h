// Scenes no training trial comes near: a fixed grid for the interpolation
// check of a generator with scene inputs (evaluation v3, "held-out grid").
//
// Grid: carry distances 0.8, 1.6 and 2.4 m, at 45 and 135 degrees to either
// side of the person's start heading, with the start table low and the end
// table high (0.65 m, 0.95 m) or the other way round: 24 scenes, away from
// the study's layout (1 m straight ahead, both tables 0.75 m).
// Hole about each point: a scene is near it when its distance is within
// kGridDistanceTolerance of the point's (relative), its angle within
// kGridAngleToleranceDeg and both heights within kGridHeightToleranceM.
// Training with scene inputs drops the trials near any point (their scene
// measured as with_scene_inputs measures it), so asking for a grid scene
// asks for a combination the generator never saw; the augmentation's scale
// (at most +/- 5 % in the served recipe) moves a kept trial's distance less
// than the hole's 10 %.
#pragma once

#include <vector>

#include "core/generate/scene_condition.h"
#include "core/generate/wgan_trainer.h"

namespace motion {

inline constexpr double kGridDistanceTolerance = 0.10;
inline constexpr double kGridAngleToleranceDeg = 10.0;
inline constexpr double kGridHeightToleranceM = 0.05;

struct SceneGridPoint {
  double distance_m = 0, angle_deg = 0;  // angle from the start heading, + to the left
  double start_table_height_m = 0, end_table_height_m = 0;
};

const std::vector<SceneGridPoint>& held_out_scene_grid();

// The scene inputs of a grid point (bowl_end_x_m, bowl_end_y_m, heights).
SceneValues scene_values(const SceneGridPoint& point);

// Whether a scene lies in the hole about any grid point.
bool near_held_out_scene(const SceneValues& scene);

// The trials whose scenes lie near no grid point, in order.
std::vector<const SynthesisTrial*> without_held_out_scenes(const std::vector<const SynthesisTrial*>& trials);

}  // namespace motion
