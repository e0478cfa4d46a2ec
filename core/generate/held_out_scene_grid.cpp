#include "core/generate/held_out_scene_grid.h"

#include <cmath>
#include <numbers>

namespace motion {
namespace {

double degrees(double radians) { return radians * 180.0 / std::numbers::pi; }

// The angle between two headings in degrees, in [0, 180].
double angle_between_deg(double a, double b) {
  const double d = std::fmod(std::abs(a - b), 360.0);
  return d > 180.0 ? 360.0 - d : d;
}

bool near(const SceneValues& scene, const SceneGridPoint& p) {
  const double distance = scene_distance_m(scene);
  if (std::abs(distance / p.distance_m - 1.0) > kGridDistanceTolerance) return false;
  if (angle_between_deg(degrees(std::atan2(scene[1], scene[0])), p.angle_deg) > kGridAngleToleranceDeg) return false;
  return std::abs(scene[2] - p.start_table_height_m) <= kGridHeightToleranceM &&
         std::abs(scene[3] - p.end_table_height_m) <= kGridHeightToleranceM;
}

}  // namespace

const std::vector<SceneGridPoint>& held_out_scene_grid() {
  static const std::vector<SceneGridPoint> grid = [] {
    std::vector<SceneGridPoint> g;
    for (double distance : {0.8, 1.6, 2.4}) {
      for (double angle : {-135.0, -45.0, 45.0, 135.0}) {
        g.push_back({distance, angle, 0.65, 0.95});
        g.push_back({distance, angle, 0.95, 0.65});
      }
    }
    return g;
  }();
  return grid;
}

SceneValues scene_values(const SceneGridPoint& p) {
  const double a = p.angle_deg * std::numbers::pi / 180.0;
  return {p.distance_m * std::cos(a), p.distance_m * std::sin(a), p.start_table_height_m, p.end_table_height_m};
}

bool near_held_out_scene(const SceneValues& scene) {
  for (const SceneGridPoint& p : held_out_scene_grid()) {
    if (near(scene, p)) return true;
  }
  return false;
}

std::vector<const SynthesisTrial*> without_held_out_scenes(const std::vector<const SynthesisTrial*>& trials) {
  std::vector<const SynthesisTrial*> kept;
  for (const SynthesisTrial* t : trials) {
    if (!near_held_out_scene(measure_scene(t->features, bowl_marker_above_table_m(t->labels.size)))) kept.push_back(t);
  }
  return kept;
}

}  // namespace motion
