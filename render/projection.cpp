#include "render/projection.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

namespace motion::render {
namespace {

// Azimuth a turns the camera about z from the front view towards the side
// view; elevation e raises it above the floor, looking down.
ViewAxes axes_from_angles(double azimuth_rad, double elevation_rad) {
  const double ca = std::cos(azimuth_rad), sa = std::sin(azimuth_rad);
  const double ce = std::cos(elevation_rad), se = std::sin(elevation_rad);
  ViewAxes a;
  a.right = Eigen::Vector3d(ca, sa, 0);
  a.forward = Eigen::Vector3d(-sa * ce, ca * ce, -se);
  a.up = a.right.cross(a.forward).normalized();
  // Clean up rounding so the axis-aligned views map exactly.
  for (Eigen::Vector3d* v : {&a.right, &a.up, &a.forward})
    for (int i = 0; i < 3; ++i)
      if (std::fabs((*v)[i]) < 1e-15) (*v)[i] = 0;
  return a;
}

std::string px(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

View parse_view(std::string_view name) {
  if (name == "front") return View::kFront;
  if (name == "side") return View::kSide;
  if (name == "top") return View::kTop;
  if (name == "three-quarter" || name == "three_quarter" || name == "3/4") return View::kThreeQuarter;
  throw std::invalid_argument("unknown view '" + std::string(name) + "' (use front, side, top or three-quarter)");
}

std::string view_name(View view) {
  switch (view) {
    case View::kFront:
      return "front";
    case View::kSide:
      return "side";
    case View::kTop:
      return "top";
    case View::kThreeQuarter:
      return "three-quarter";
  }
  return "?";
}

std::vector<std::string> view_names() { return {"front", "side", "top", "three-quarter"}; }

ViewAxes view_axes(View view) {
  constexpr double kPi = std::numbers::pi;
  switch (view) {
    case View::kFront:
      return axes_from_angles(0, 0);
    case View::kSide:
      return axes_from_angles(kPi / 2, 0);
    case View::kTop:
      return axes_from_angles(0, kPi / 2);
    case View::kThreeQuarter:
      return axes_from_angles(-kPi / 4, kPi / 6);
  }
  return axes_from_angles(0, 0);
}

void WorldBox::add(const Eigen::Vector3d& p) {
  if (!p.allFinite()) return;
  lo = lo.cwiseMin(p);
  hi = hi.cwiseMax(p);
}

void WorldBox::add(const WorldBox& other) {
  if (other.empty()) return;
  add(other.lo);
  add(other.hi);
}

ScreenBox screen_box(View view, const WorldBox& box) {
  if (box.empty()) throw std::invalid_argument("projection: nothing to draw (no finite point)");
  const ViewAxes axes = view_axes(view);
  ScreenBox s{1e300, -1e300, 1e300, -1e300};
  for (int c = 0; c < 8; ++c) {  // the box's corners
    const Eigen::Vector3d p((c & 1) ? box.hi.x() : box.lo.x(), (c & 2) ? box.hi.y() : box.lo.y(),
                            (c & 4) ? box.hi.z() : box.lo.z());
    const double u = axes.right.dot(p), v = axes.up.dot(p);
    s.umin = std::min(s.umin, u);
    s.umax = std::max(s.umax, u);
    s.vmin = std::min(s.vmin, v);
    s.vmax = std::max(s.vmax, v);
  }
  return s;
}

Projection::Projection(View view, const WorldBox& box, const PixelRect& rect, double margin_px, double min_extent_m)
    : view_(view), axes_(view_axes(view)), rect_(rect) {
  const ScreenBox s = screen_box(view, box);
  const double inner_w = rect.width - 2 * margin_px;
  const double inner_h = rect.height - 2 * margin_px;
  if (!(inner_w > 0) || !(inner_h > 0))
    throw std::invalid_argument("projection: a " + px(rect.width) + " x " + px(rect.height) +
                                " px rectangle has no room inside a margin of " + px(margin_px) + " px");
  scale_ = std::min(inner_w / std::max(s.width(), min_extent_m), inner_h / std::max(s.height(), min_extent_m));
  u0_ = 0.5 * (s.umin + s.umax);
  v0_ = 0.5 * (s.vmin + s.vmax);
}

Projection::Projection(View view, double u_centre, double v_centre, double pixels_per_metre, const PixelRect& rect)
    : view_(view), axes_(view_axes(view)), rect_(rect), scale_(pixels_per_metre), u0_(u_centre), v0_(v_centre) {
  if (!(pixels_per_metre > 0) || !std::isfinite(pixels_per_metre))
    throw std::invalid_argument("projection: the scale must be a finite number > 0");
}

Eigen::Vector2d Projection::to_pixel(const Eigen::Vector3d& p) const {
  const double u = axes_.right.dot(p) - u0_;
  const double v = axes_.up.dot(p) - v0_;
  return {rect_.x + 0.5 * rect_.width + u * scale_, rect_.y + 0.5 * rect_.height - v * scale_};
}

}  // namespace motion::render
