#include "core/generate/scene_condition.h"

#include <cmath>
#include <stdexcept>

#include "core/mocap/naming/label_vocabulary.h"
#include "core/mocap/naming/markers.h"

namespace motion {
namespace {

constexpr int64_t kLasi = 7, kRasi = 8, kLpsi = 9, kRpsi = 10, kBowl = 15;

double heading_from_waist(const auto& at) {
  const double lx = at(kLasi, 0) + at(kLpsi, 0) - at(kRasi, 0) - at(kRpsi, 0);
  const double ly = at(kLasi, 1) + at(kLpsi, 1) - at(kRasi, 1) - at(kRpsi, 1);
  return std::atan2(-lx, ly);  // forward is the left direction turned by -90 degrees
}

}  // namespace

const std::array<std::string, kSceneInputs>& scene_input_names() {
  static const std::array<std::string, kSceneInputs> names = {"bowl_end_x_m", "bowl_end_y_m", "start_table_height_m",
                                                              "end_table_height_m"};
  return names;
}

double pelvis_heading(const FeatureMatrix& motion, int64_t frame) {
  return heading_from_waist([&](int64_t m, int a) { return static_cast<double>(motion(frame, 3 * m + a)); });
}

double pelvis_heading(const Trial& motion, int64_t frame) {
  const int64_t columns[] = {motion.required_marker_index("LASI"), motion.required_marker_index("RASI"),
                             motion.required_marker_index("LPSI"), motion.required_marker_index("RPSI")};
  return heading_from_waist([&](int64_t m, int a) { return motion.at(frame, columns[m - kLasi], a); });
}

SceneValues measure_scene(const FeatureMatrix& motion, double marker_above_table_m) {
  if (motion.rows() < 2 || motion.cols() != 3 * kMarkerCount) {
    throw std::invalid_argument("measure_scene: a motion of at least 2 frames x 48 values is needed");
  }
  const int64_t last = motion.rows() - 1;
  const double h = pelvis_heading(motion, 0);
  const double dx = motion(last, 3 * kBowl) - motion(0, 3 * kBowl);
  const double dy = motion(last, 3 * kBowl + 1) - motion(0, 3 * kBowl + 1);
  const double c = std::cos(h), s = std::sin(h);
  return {c * dx + s * dy, -s * dx + c * dy, motion(0, 3 * kBowl + 2) - marker_above_table_m,
          motion(last, 3 * kBowl + 2) - marker_above_table_m};
}

double bowl_marker_above_table_m(const std::string& size) { return bowl_size(size).height_m + kBowlMarkerAboveRimM; }

}  // namespace motion
