#include "core/eval/torso_box.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>

namespace motion {

double TorsoBox::distance(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d r = p - hip;
  const double along = r.dot(up);
  const double du = std::max({0.0, -along, along - length});
  const double dl = std::max(0.0, std::abs(r.dot(lateral)) - half_width);
  const double dd = std::max(0.0, std::abs(r.dot(depth)) - half_depth);
  return std::sqrt(du * du + dl * dl + dd * dd);
}

bool TorsoBox::contains(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d r = p - hip;
  const double along = r.dot(up);
  return along >= 0 && along <= length && std::abs(r.dot(lateral)) <= half_width &&
         std::abs(r.dot(depth)) <= half_depth;
}

TorsoExit TorsoBox::exit(const Eigen::Vector3d& p, double margin) const {
  const Eigen::Vector3d r = p - hip;
  const double along = r.dot(up), side = r.dot(lateral), front = r.dot(depth);
  // Depth below each face of the grown box, with that face's outward normal.
  const std::array<TorsoExit, 4> faces{{
      {along + margin, -up},
      {length + margin - along, up},
      {half_width + margin - std::abs(side), side >= 0 ? lateral : Eigen::Vector3d(-lateral)},
      {half_depth + margin - std::abs(front), front >= 0 ? depth : Eigen::Vector3d(-depth)},
  }};
  const auto nearest = std::min_element(faces.begin(), faces.end(),
                                        [](const TorsoExit& a, const TorsoExit& b) { return a.depth < b.depth; });
  if (!valid || !(nearest->depth > 0)) return {};
  return *nearest;
}

TorsoBox torso_box(const TorsoMarkers& m) {
  TorsoBox box;
  const Eigen::Vector3d front = 0.5 * (m.lasi + m.rasi);
  const Eigen::Vector3d back = 0.5 * (m.lpsi + m.rpsi);
  box.hip = 0.5 * (front + back);
  const Eigen::Vector3d axis = 0.5 * (m.lsho + m.rsho) - box.hip;
  box.length = axis.norm();
  if (!(box.length > 1e-6)) return box;
  box.up = axis / box.length;
  Eigen::Vector3d lateral = m.rsho - m.lsho;
  lateral -= lateral.dot(box.up) * box.up;
  const double width = lateral.norm();
  if (!(width > 1e-6)) return box;
  box.lateral = lateral / width;
  box.half_width = 0.5 * width;
  box.depth = box.up.cross(box.lateral);
  box.half_depth = 0.5 * std::abs((front - back).dot(box.depth));
  box.valid = true;
  return box;
}

}  // namespace motion
