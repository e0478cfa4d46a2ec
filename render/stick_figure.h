// The study's stick figure (report chapter 4.2, rendered there in Blender):
// the markers as dots, bones as segments between markers, a pelvis point at
// the mean of the four waist markers (LASI RASI LPSI RPSI) and a head point
// at the mean of the four head markers (LFHD RFHD LBHD RBHD), the bowl as a
// ring about the BOWL marker. The pelvis and head points and the bones to
// them (neck: head - C7, spine: C7 - pelvis) are inferred; everything else is
// measured.
//
// Any trial can be drawn. Its markers are first mapped onto the canonical 16
// (core/mocap/naming/marker_mapping.h: subject prefixes, an optional alias table);
// only markers that map are drawn, and a bone or inferred point is drawn in
// a frame only when all the markers it needs are present there. A trial none
// of whose markers map (another lab's marker set) is drawn as plain dots of
// all its markers, without bones: `skeleton` is false then.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/mocap/naming/marker_mapping.h"
#include "core/mocap/skeleton/skeleton.h"
#include "core/mocap/trial.h"

namespace motion::render {

// A bone between two canonical markers, or an inferred point ("pelvis", "head").
struct BoneSpec {
  const char* from;
  const char* to;
};
// The bones drawn, in drawing order: head ring, shoulders, arms (shoulder to
// hand: the markers have no elbow), torso sides, waist ring, legs (front
// waist marker to toe), and the inferred neck and spine.
const std::vector<BoneSpec>& stick_figure_bones();

struct FigureSource {
  Trial trial;                       // canonical 16 in kMarkerNames order when skeleton, else the raw markers
  bool skeleton = true;              // false: no marker maps onto the canonical set (dots only)
  std::vector<std::string> drawn;    // marker names that can appear (canonical, or raw when !skeleton)
  std::vector<std::string> missing;  // canonical markers without a source (skeleton only)
  std::vector<std::string> unused;   // source markers not drawn (skeleton only)
  double bowl_radius_m = 0.10;       // from the trial's size label (S M L XL), else 0.10 m
  std::optional<Skeleton> solved;    // the skeleton fitted to `trial`, when it is drawn (trial_render.h)

  // One line for the user: what is drawn of the trial.
  std::string summary() const;
};

// Throws std::invalid_argument for a trial with no frames or no markers, or
// whose positions do not have frames x markers x 3 values (and whatever
// map_to_canonical_markers throws for bad aliases).
FigureSource figure_source(const Trial& raw, const MarkerAliases& aliases = {});

// The bowl's radius for a size label (half the diameter of markers.md); 0.10 m otherwise.
double bowl_radius_for_size(const std::string& size);

struct Segment {
  Eigen::Vector3d a, b;
};

// One frame of the figure, in world coordinates (metres).
struct StickFigure {
  std::vector<Eigen::Vector3d> markers;   // measured markers present in the frame
  std::vector<std::string> marker_names;  // beside markers
  std::vector<Segment> bones;             // between measured markers
  std::vector<Segment> inferred_bones;    // to the inferred points
  std::optional<Eigen::Vector3d> pelvis, head;
  std::optional<Eigen::Vector3d> bowl;  // the BOWL marker: centre of the ring
  double bowl_radius_m = 0.10;
};

// Frame `frame` (0 .. frames - 1, else std::out_of_range) of the source.
StickFigure stick_figure(const FigureSource& source, int64_t frame);

}  // namespace motion::render
