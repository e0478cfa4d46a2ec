// Where the two tables stand in a simulated trial: the study's layout, or a
// varied one drawn per trial.
//
// A varied layout keeps the first table as in the study and places the
// second anywhere a person could use it: the bowl's end spot at a distance
// uniform in [min_distance_m, max_distance_m] from its start spot, in a
// direction uniform in [-180, 180] degrees relative to the direction from the
// participant's pivot to the start spot (positive: to the participant's left),
// each table's height uniform in [min_height_m, max_height_m]. A share
// (study_share) of the trials keeps the study's layout, so it stays one scene
// among the others. The draws come from a stream of their own
// (derive_seed(trial seed, kSceneStream)), so varying the scenes changes
// nothing else that is drawn for a trial.
#pragma once

#include <cstdint>
#include <string>

namespace motion::sim {

enum class SceneMode { kStudy, kVaried };
std::string to_string(SceneMode mode);
SceneMode parse_scene_mode(const std::string& name);  // "study" or "varied"; std::invalid_argument otherwise

struct SceneOptions {
  SceneMode mode = SceneMode::kStudy;
  double study_share = 0.2;
  double min_distance_m = 0.4, max_distance_m = 3.0;
  double min_height_m = 0.55, max_height_m = 1.05;
};

// One trial's layout relative to the study's first table.
struct SceneLayout {
  bool study = true;        // the study's layout (the fields below are then unused)
  double distance_m = 1.0;  // end spot minus start spot, horizontal
  double bearing_rad = 0;   // of that vector relative to the pivot-to-start direction
  double start_height_m = 0.75, end_height_m = 0.75;
};

inline constexpr uint64_t kSceneStream = 0x5ce7e;

// The layout of the trial with `trial_seed` (always the study's in kStudy mode).
SceneLayout draw_scene_layout(uint64_t trial_seed, const SceneOptions& options);

}  // namespace motion::sim
