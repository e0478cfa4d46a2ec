#include "core/export/bvh_writer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "core/io/atomic_file.h"

namespace motion {
namespace {

constexpr double kDegrees = 180.0 / std::numbers::pi;

std::string formatted(const char* format, double a, double b, double c) {
  char line[128];
  std::snprintf(line, sizeof line, format, a, b, c);
  return line;
}

std::vector<int> children_of(const AnimationRig& rig, int joint) {
  std::vector<int> children;
  for (std::size_t c = 0; c < rig.joints.size(); ++c)
    if (rig.joints[c].parent == joint) children.push_back(static_cast<int>(c));
  return children;
}

void write_joint(const AnimationRig& rig, int joint, int depth, std::string& out) {
  const RigJoint& j = rig.joints[static_cast<std::size_t>(joint)];
  const std::string indent(static_cast<std::size_t>(2 * depth), ' ');
  const std::string inner = indent + "  ";
  out += indent + (j.parent < 0 ? "ROOT " : "JOINT ") + j.name + "\n" + indent + "{\n";
  out += inner + formatted("OFFSET %.6f %.6f %.6f\n", j.offset.x(), j.offset.y(), j.offset.z());
  out += inner + (j.parent < 0 ? "CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
                               : "CHANNELS 3 Zrotation Xrotation Yrotation\n");
  for (const int c : children_of(rig, joint)) {
    const RigJoint& child = rig.joints[static_cast<std::size_t>(c)];
    if (!child.end) {
      write_joint(rig, c, depth + 1, out);
      continue;
    }
    out += inner + "End Site\n" + inner + "{\n";
    out += inner + formatted("  OFFSET %.6f %.6f %.6f\n", child.offset.x(), child.offset.y(), child.offset.z());
    out += inner + "}\n";
  }
  out += indent + "}\n";
}

// `angle` plus the multiple of 360 degrees nearest to `previous`.
double continued(double angle, double previous) { return angle + 360.0 * std::round((previous - angle) / 360.0); }

}  // namespace

Eigen::Vector3d zxy_euler_degrees(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d r = q.normalized().toRotationMatrix();
  const double x = std::asin(std::clamp(r(2, 1), -1.0, 1.0));
  double z, y;
  if (std::fabs(r(2, 1)) < 1 - 1e-12) {
    z = std::atan2(-r(0, 1), r(1, 1));
    y = std::atan2(-r(2, 0), r(2, 2));
  } else {  // gimbal lock: x = +-90 degrees, only z +- y is defined; y = 0
    z = std::atan2(r(1, 0), r(0, 0));
    y = 0;
  }
  return {z * kDegrees, x * kDegrees, y * kDegrees};
}

std::string write_bvh(const AnimationRig& rig) {
  std::string out = "HIERARCHY\n";
  write_joint(rig, 0, 0, out);
  char header[96];
  std::snprintf(header, sizeof header, "MOTION\nFrames: %lld\nFrame Time: %.9g\n", static_cast<long long>(rig.frames),
                1.0 / rig.frame_rate_hz);
  out += header;
  std::vector<Eigen::Vector3d> previous(rig.joints.size(), Eigen::Vector3d::Zero());
  for (int64_t f = 0; f < rig.frames; ++f) {
    const auto frame = static_cast<std::size_t>(f);
    const Eigen::Vector3d& root = rig.root_positions[frame];
    std::string line = formatted("%.6f %.6f %.6f", root.x(), root.y(), root.z());
    for (std::size_t j = 0; j < rig.joints.size(); ++j) {
      if (rig.joints[j].end) continue;
      Eigen::Vector3d angles = zxy_euler_degrees(rig.rotations[frame][j]);
      for (int a = 0; a < 3; ++a) angles[a] = continued(angles[a], previous[j][a]);
      previous[j] = angles;
      line += formatted(" %.6f %.6f %.6f", angles[0], angles[1], angles[2]);
    }
    out += line + "\n";
  }
  return out;
}

void write_bvh_file(const std::string& path, const AnimationRig& rig) { write_file_atomically(path, write_bvh(rig)); }

}  // namespace motion
