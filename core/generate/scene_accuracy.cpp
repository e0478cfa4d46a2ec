#include "core/generate/scene_accuracy.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/eval/quantile.h"
#include "core/generate/held_out_scene_grid.h"

namespace motion {

SceneErrorStats scene_error_stats(const std::vector<SceneValues>& requested, const std::vector<SceneValues>& measured) {
  if (requested.size() != measured.size())
    throw std::invalid_argument("scene_error_stats: one measurement per request");
  std::vector<double> end, start_height, end_height, distance;
  double sum = 0;
  for (std::size_t i = 0; i < requested.size(); ++i) {
    const SceneValues& r = requested[i];
    const SceneValues& m = measured[i];
    end.push_back(std::hypot(m[0] - r[0], m[1] - r[1]));
    sum += end.back();
    start_height.push_back(std::abs(m[2] - r[2]));
    end_height.push_back(std::abs(m[3] - r[3]));
    distance.push_back(scene_distance_m(r));
  }
  SceneErrorStats s;
  s.n = static_cast<int64_t>(requested.size());
  s.end_error_median_m = quantile(end, 0.5);
  s.end_error_p95_m = quantile(end, 0.95);
  s.end_error_mean_m = end.empty() ? std::numeric_limits<double>::quiet_NaN() : sum / static_cast<double>(end.size());
  s.start_height_error_median_m = quantile(start_height, 0.5);
  s.end_height_error_median_m = quantile(end_height, 0.5);
  s.requested_distance_median_m = quantile(distance, 0.5);
  return s;
}

SceneErrorStats scene_errors(const GeneratorModel& model, const std::vector<const SynthesisTrial*>& trials,
                             uint64_t seed, std::optional<double> truncation) {
  if (model.schema().scene_inputs().size() != kSceneInputs) {
    throw std::invalid_argument("scene_errors: the generator has no scene inputs");
  }
  std::vector<ConditionLabels> labels;
  std::vector<SceneValues> requested, measured;
  for (const SynthesisTrial* t : trials) {
    labels.push_back(synthesis_condition(model.schema(), t->labels, t->features));
    SceneValues r{};
    for (std::size_t i = 0; i < kSceneInputs; ++i) r[i] = model.schema().scene_value(labels.back(), i);
    requested.push_back(r);
  }
  const std::vector<GeneratedMotion> generated = model.generate_each(labels, seed, truncation);
  for (std::size_t i = 0; i < generated.size(); ++i) {
    measured.push_back(
        measure_scene(to_feature_matrix(generated[i].trial), bowl_marker_above_table_m(trials[i]->labels.size)));
  }
  return scene_error_stats(requested, measured);
}

SceneErrorStats scene_grid_errors(const GeneratorModel& model, uint64_t seed, int per_cell, const std::string& size) {
  const ConditionSchema& schema = model.schema();
  if (schema.scene_inputs().size() != kSceneInputs) {
    throw std::invalid_argument("scene_grid_errors: the generator has no scene inputs");
  }
  std::vector<ConditionLabels> labels;
  std::vector<SceneValues> requested, measured;
  for (const SceneGridPoint& p : held_out_scene_grid()) {
    const SceneValues scene = scene_values(p);
    for (int64_t cell = 0; cell < schema.cell_count(); ++cell) {
      ConditionLabels l = schema.cell_labels(cell);
      for (std::size_t i = 0; i < kSceneInputs; ++i) l[schema.scene_inputs()[i].name] = scene_value_text(scene[i]);
      for (int k = 0; k < per_cell; ++k) {
        labels.push_back(l);
        requested.push_back(scene);
      }
    }
  }
  const std::vector<GeneratedMotion> generated = model.generate_each(labels, seed);
  const double above = bowl_marker_above_table_m(size);
  for (const GeneratedMotion& g : generated) measured.push_back(measure_scene(to_feature_matrix(g.trial), above));
  return scene_error_stats(requested, measured);
}

}  // namespace motion
