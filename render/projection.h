// Where a world point (metres, right-handed, z up) lands in a picture: an
// orthographic camera for one of four views, fitted to a box of the world so
// the box fills a pixel rectangle (uniform scale, centred, with a margin).
//
//   view           looks along         screen right   screen up
//   front          +y (from -y)        +x             +z
//   side           -x (from +x)        +y             +z
//   top            -z (from above)     +x             +y
//   three-quarter  from (-x, -y), 45 degrees between front and side, 30 degrees above the floor
//
// Pixel coordinates: x to the right, y down, (0, 0) the top-left corner of
// the picture; a pixel's centre is at (i + 0.5, j + 0.5).
#pragma once

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

namespace motion::render {

enum class View { kFront, kSide, kTop, kThreeQuarter };

// "front", "side", "top", "three-quarter" (also "three_quarter", "3/4");
// anything else throws std::invalid_argument listing the names.
View parse_view(std::string_view name);
std::string view_name(View view);
std::vector<std::string> view_names();

// The camera's unit axes in the world: screen right, screen up, and the
// viewing direction into the picture (forward = up x right).
struct ViewAxes {
  Eigen::Vector3d right, up, forward;
};
ViewAxes view_axes(View view);

// An axis-aligned box of the world; empty until a finite point is added.
struct WorldBox {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300);
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-1e300);
  void add(const Eigen::Vector3d& p);  // ignored unless all three coordinates are finite
  void add(const WorldBox& other);
  bool empty() const { return lo.x() > hi.x(); }
};

struct PixelRect {
  double x = 0, y = 0, width = 0, height = 0;
};

// The box's extent on screen (metres along the view's right and up axes).
struct ScreenBox {
  double umin = 0, umax = 0, vmin = 0, vmax = 0;
  double width() const { return umax - umin; }
  double height() const { return vmax - vmin; }
};
ScreenBox screen_box(View view, const WorldBox& box);  // std::invalid_argument for an empty box

class Projection {
 public:
  // Fits the box's projection into `rect` less `margin_px` on every side. A
  // box thinner than min_extent_m on screen is widened to it (about its
  // centre) so a single point or a flat scene still gets a sensible scale.
  // Throws std::invalid_argument for an empty box or a rectangle with no room
  // inside the margin.
  Projection(View view, const WorldBox& box, const PixelRect& rect, double margin_px = 8, double min_extent_m = 0.5);
  // A given scale, with the screen point (u_centre, v_centre) at the rectangle's centre.
  Projection(View view, double u_centre, double v_centre, double pixels_per_metre, const PixelRect& rect);

  Eigen::Vector2d to_pixel(const Eigen::Vector3d& p) const;
  // Distance along the viewing direction (larger = farther from the camera).
  double depth(const Eigen::Vector3d& p) const { return axes_.forward.dot(p); }
  double pixels_per_metre() const { return scale_; }
  View view() const { return view_; }
  const PixelRect& rect() const { return rect_; }

 private:
  View view_;
  ViewAxes axes_;
  PixelRect rect_;
  double scale_ = 1;
  double u0_ = 0, v0_ = 0;  // screen coordinates (metres) of the rectangle's centre
};

}  // namespace motion::render
