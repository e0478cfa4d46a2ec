// Painting one frame of a stick figure (stick_figure.h) over the floor with
// cairo, through a Projection. The floor is a grey plane at the lowest of
// z = 0 and the trial's lowest sample, under the whole trial's footprint
// (0.3 m around it, snapped outwards to the 0.5 m grid drawn on it). Drawing
// order: floor, bowl ring, measured bones, inferred bones, inferred points,
// measured markers (so a marker's dot is on top, in colours::kMeasured).
#pragma once

#include <cairo.h>

#include <cstdint>
#include <vector>

#include "render/projection.h"
#include "render/skeleton_figure.h"
#include "render/stick_figure.h"

namespace motion::render {

struct Floor {
  double z = 0;
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;  // the plane's extent
  double grid_m = 0.5;
};

Floor floor_under(const FigureSource& source);

// Everything drawn for the given frames: markers, inferred points, bowl ring, floor.
WorldBox scene_box(const FigureSource& source, const std::vector<int64_t>& frames, const Floor& floor);

// Sizes in pixels of the figure's parts for a projection's scale.
struct FigureSizes {
  double marker_radius, inferred_radius, bone_width;
};
FigureSizes figure_sizes(const Projection& projection);

void paint_floor(cairo_t* cr, const Projection& projection, const Floor& floor);
void paint_figure(cairo_t* cr, const Projection& projection, const StickFigure& figure);
// The skeleton's bones (a little thinner than the stick figure's) and its
// joints as dots, in colours::kSkeleton; drawn after the stick figure when
// both are shown.
void paint_skeleton(cairo_t* cr, const Projection& projection, const SkeletonFigure& figure);

}  // namespace motion::render
