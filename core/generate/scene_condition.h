// The scene of a carry as a generator's continuous condition: where the
// bowl ends relative to where it starts, in the person's frame at the start,
// and the heights of the two tables.
//
//   bowl_end_x_m, bowl_end_y_m   the BOWL marker's last sample minus its first,
//                                horizontal, turned into the start frame: x
//                                where the pelvis faces at the first frame,
//                                y to its left (the pelvis heading is the
//                                normal of the line from the right to the left
//                                waist markers, RASI+RPSI to LASI+LPSI)
//   start_table_height_m,        the BOWL marker's first / last height less
//   end_table_height_m           the marker's height above the table (the
//                                bowl's height for the trial's size plus
//                                kBowlMarkerAboveRimM)
//
// Measured on a motion's 32 synthesis frames (metres), so an augmented copy
// (turned, scaled, moved) is measured as it is, and a generated motion can
// be checked against the scene it was asked for.
#pragma once

#include <array>
#include <string>

#include "core/mocap/preprocessing/sampling.h"
#include "core/mocap/trial.h"

namespace motion {

inline constexpr int kSceneInputs = 4;
// The inputs' names, as condition labels and as the Placement fields.
const std::array<std::string, kSceneInputs>& scene_input_names();
inline constexpr double kBowlMarkerAboveRimM = 0.005;

using SceneValues = std::array<double, kSceneInputs>;

// The pelvis heading (rad, about +z from +x) at a frame of a feature matrix
// or a trial on the canonical markers.
double pelvis_heading(const FeatureMatrix& motion, int64_t frame);
double pelvis_heading(const Trial& motion, int64_t frame);

// The scene of a motion; `marker_above_table_m` is the BOWL marker's height
// above the table it stands on.
SceneValues measure_scene(const FeatureMatrix& motion, double marker_above_table_m);
// The BOWL marker's height above its table for a size label (S M L XL).
double bowl_marker_above_table_m(const std::string& size);

// The horizontal carry distance of a scene (metres).
inline double scene_distance_m(const SceneValues& v) { return std::hypot(v[0], v[1]); }

}  // namespace motion
