// The solved skeleton (core/mocap/skeleton/skeleton.h) as a figure to draw beside or
// instead of the marker stick figure: the 19 joints as dots and 18 bones
// between them, with the elbows and knees the markers do not have:
// pelvis to hips and to the lumbar joint, spine, neck, head; thorax to the
// shoulders, upper arms, forearms to the hands; thighs, shanks, feet to the
// toes.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/mocap/skeleton/skeleton.h"
#include "render/stick_figure.h"

namespace motion::render {

// What a picture draws of a trial: its markers (the stick figure), the
// skeleton fitted to them, or both over each other.
enum class FigureDraw { kMarkers, kSkeleton, kBoth };
FigureDraw parse_figure_draw(const std::string& name);  // markers | skeleton | both, else std::invalid_argument
const char* figure_draw_name(FigureDraw draw);
inline bool draws_markers(FigureDraw d) { return d != FigureDraw::kSkeleton; }
inline bool draws_skeleton(FigureDraw d) { return d != FigureDraw::kMarkers; }

// The bones drawn, as pairs of joints.
const std::vector<std::pair<Joint, Joint>>& skeleton_bones();

// One frame of the skeleton, in world coordinates (metres).
struct SkeletonFigure {
  std::vector<Eigen::Vector3d> joints;  // kJointCount of them; none in a frame the solver did not fit
  std::vector<Segment> bones;           // skeleton_bones() order
};

// Frame `frame` (0 .. frames - 1, else std::out_of_range) of the skeleton.
SkeletonFigure skeleton_figure(const Skeleton& skeleton, int64_t frame);

}  // namespace motion::render
