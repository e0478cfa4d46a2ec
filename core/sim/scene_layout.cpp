#include "core/sim/scene_layout.h"

#include <numbers>
#include <stdexcept>

#include "core/random/random.h"

namespace motion::sim {

std::string to_string(SceneMode mode) { return mode == SceneMode::kStudy ? "study" : "varied"; }

SceneMode parse_scene_mode(const std::string& name) {
  if (name == "study") return SceneMode::kStudy;
  if (name == "varied") return SceneMode::kVaried;
  throw std::invalid_argument("unknown scene mode '" + name + "' (study, varied)");
}

SceneLayout draw_scene_layout(uint64_t trial_seed, const SceneOptions& options) {
  SceneLayout layout;
  if (options.mode == SceneMode::kStudy) return layout;
  RandomStream rng(derive_seed(trial_seed, kSceneStream));
  if (rng.bernoulli(options.study_share)) return layout;
  layout.study = false;
  layout.distance_m = rng.uniform(options.min_distance_m, options.max_distance_m);
  layout.bearing_rad = rng.uniform(-std::numbers::pi, std::numbers::pi);
  layout.start_height_m = rng.uniform(options.min_height_m, options.max_height_m);
  layout.end_height_m = rng.uniform(options.min_height_m, options.max_height_m);
  return layout;
}

}  // namespace motion::sim
