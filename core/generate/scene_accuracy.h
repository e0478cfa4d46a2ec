// Does a generator put the bowl where it is asked? For a generator with scene
// inputs: motions asked for the scenes of real trials, each measured as its
// own scene (measure_scene), against the request.
//
//   end error      horizontal distance between the measured and the requested
//                  end of the bowl in the person's start frame (metres)
//   height errors  |measured - requested| table height at the start and the end,
//                  the measured one with the requesting trial's bowl size
//
// Quantiles interpolate linearly between order statistics (q (n - 1)).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/generate/generator_model.h"
#include "core/generate/scene_condition.h"
#include "core/generate/wgan_trainer.h"

namespace motion {

struct SceneErrorStats {
  int64_t n = 0;
  double end_error_median_m = 0, end_error_p95_m = 0, end_error_mean_m = 0;
  double start_height_error_median_m = 0, end_height_error_median_m = 0;
  double requested_distance_median_m = 0;
};

// Over pairs of requested and measured scenes (same length; NaN figures when empty).
SceneErrorStats scene_error_stats(const std::vector<SceneValues>& requested, const std::vector<SceneValues>& measured);

// One motion per trial (its labels and scene, motion i from derive_seed(seed, i)),
// measured against the request. Throws std::invalid_argument for a model without
// scene inputs.
SceneErrorStats scene_errors(const GeneratorModel& model, const std::vector<const SynthesisTrial*>& trials,
                             uint64_t seed, std::optional<double> truncation = std::nullopt);

// The held-out grid (held_out_scene_grid.h): `per_cell` motions for every
// grid scene and schema cell (motion i from derive_seed(seed, i)), measured
// as if the bowl were of size `size` (the grid has no trials to take it from;
// only the height errors depend on it). Throws std::invalid_argument for a
// model without scene inputs.
SceneErrorStats scene_grid_errors(const GeneratorModel& model, uint64_t seed, int per_cell,
                                  const std::string& size = "M");

}  // namespace motion
