#include "render/scene_painter.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "render/colour.h"

namespace motion::render {
namespace {

void set_colour(cairo_t* cr, const Colour& c) { cairo_set_source_rgb(cr, c.red(), c.green(), c.blue()); }

void line_to(cairo_t* cr, const Eigen::Vector2d& p) { cairo_line_to(cr, p.x(), p.y()); }

void stroke_segment(cairo_t* cr, const Projection& pr, const Segment& s) {
  const Eigen::Vector2d a = pr.to_pixel(s.a), b = pr.to_pixel(s.b);
  cairo_move_to(cr, a.x(), a.y());
  cairo_line_to(cr, b.x(), b.y());
  cairo_stroke(cr);
}

void fill_dot(cairo_t* cr, const Projection& pr, const Eigen::Vector3d& p, double radius) {
  const Eigen::Vector2d c = pr.to_pixel(p);
  cairo_new_sub_path(cr);
  cairo_arc(cr, c.x(), c.y(), radius, 0, 2 * std::numbers::pi);
  cairo_fill(cr);
}

constexpr int kRingPoints = 48;

Eigen::Vector3d ring_point(const Eigen::Vector3d& centre, double r, int i) {
  const double a = 2 * std::numbers::pi * i / kRingPoints;
  return centre + Eigen::Vector3d(r * std::cos(a), r * std::sin(a), 0);
}

}  // namespace

Floor floor_under(const FigureSource& source) {
  const Trial& t = source.trial;
  WorldBox box;
  for (int64_t f = 0; f < t.frames; ++f)
    for (int64_t m = 0; m < t.markers(); ++m)
      if (t.present(f, m)) box.add(Eigen::Vector3d(t.at(f, m, 0), t.at(f, m, 1), t.at(f, m, 2)));
  Floor floor;
  if (box.empty()) {  // no sample at all: a 1 m square at the origin
    floor.x0 = floor.y0 = -0.5;
    floor.x1 = floor.y1 = 0.5;
    return floor;
  }
  floor.z = std::min(0.0, box.lo.z());
  const double pad = 0.3, g = floor.grid_m;
  floor.x0 = std::floor((box.lo.x() - pad) / g) * g;
  floor.x1 = std::ceil((box.hi.x() + pad) / g) * g;
  floor.y0 = std::floor((box.lo.y() - pad) / g) * g;
  floor.y1 = std::ceil((box.hi.y() + pad) / g) * g;
  return floor;
}

WorldBox scene_box(const FigureSource& source, const std::vector<int64_t>& frames, const Floor& floor) {
  WorldBox box;
  box.add(Eigen::Vector3d(floor.x0, floor.y0, floor.z));
  box.add(Eigen::Vector3d(floor.x1, floor.y1, floor.z));
  for (const int64_t f : frames) {
    const StickFigure fig = stick_figure(source, f);
    for (const auto& p : fig.markers) box.add(p);
    if (fig.bowl) {
      box.add(*fig.bowl + Eigen::Vector3d(fig.bowl_radius_m, fig.bowl_radius_m, 0));
      box.add(*fig.bowl - Eigen::Vector3d(fig.bowl_radius_m, fig.bowl_radius_m, 0));
    }
  }
  return box;
}

FigureSizes figure_sizes(const Projection& projection) {
  const double ppm = projection.pixels_per_metre();
  FigureSizes s;
  s.marker_radius = std::clamp(0.02 * ppm, 1.5, 4.5);
  s.inferred_radius = 1.25 * s.marker_radius;
  s.bone_width = std::clamp(0.010 * ppm, 1.0, 3.5);
  return s;
}

void paint_floor(cairo_t* cr, const Projection& pr, const Floor& floor) {
  cairo_save(cr);
  const Eigen::Vector3d corners[4] = {{floor.x0, floor.y0, floor.z},
                                      {floor.x1, floor.y0, floor.z},
                                      {floor.x1, floor.y1, floor.z},
                                      {floor.x0, floor.y1, floor.z}};
  cairo_new_path(cr);
  for (const auto& c : corners) line_to(cr, pr.to_pixel(c));
  cairo_close_path(cr);
  set_colour(cr, colours::kFloor);
  cairo_fill_preserve(cr);
  set_colour(cr, colours::kFloorEdge);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
  set_colour(cr, colours::kFloorGrid);
  cairo_set_line_width(cr, 0.75);
  const double g = floor.grid_m;
  for (double x = floor.x0 + g; x < floor.x1 - 1e-9; x += g)
    stroke_segment(cr, pr, {{x, floor.y0, floor.z}, {x, floor.y1, floor.z}});
  for (double y = floor.y0 + g; y < floor.y1 - 1e-9; y += g)
    stroke_segment(cr, pr, {{floor.x0, y, floor.z}, {floor.x1, y, floor.z}});
  cairo_restore(cr);
}

void paint_figure(cairo_t* cr, const Projection& pr, const StickFigure& fig) {
  cairo_save(cr);
  const FigureSizes size = figure_sizes(pr);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_width(cr, size.bone_width);
  if (fig.bowl) {
    set_colour(cr, colours::kBowl);
    cairo_new_path(cr);
    for (int i = 0; i < kRingPoints; ++i) line_to(cr, pr.to_pixel(ring_point(*fig.bowl, fig.bowl_radius_m, i)));
    cairo_close_path(cr);
    cairo_stroke(cr);
  }
  set_colour(cr, colours::kBone);
  for (const Segment& s : fig.bones) stroke_segment(cr, pr, s);
  set_colour(cr, colours::kInferred);
  for (const Segment& s : fig.inferred_bones) stroke_segment(cr, pr, s);
  for (const auto& p : {fig.pelvis, fig.head})
    if (p) fill_dot(cr, pr, *p, size.inferred_radius);
  set_colour(cr, colours::kMeasured);
  for (const auto& p : fig.markers) fill_dot(cr, pr, p, size.marker_radius);
  cairo_restore(cr);
}

void paint_skeleton(cairo_t* cr, const Projection& pr, const SkeletonFigure& fig) {
  cairo_save(cr);
  const FigureSizes size = figure_sizes(pr);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_width(cr, 0.8 * size.bone_width);
  set_colour(cr, colours::kSkeleton);
  for (const Segment& s : fig.bones) stroke_segment(cr, pr, s);
  for (const Eigen::Vector3d& j : fig.joints) fill_dot(cr, pr, j, 0.8 * size.marker_radius);
  cairo_restore(cr);
}

}  // namespace motion::render
