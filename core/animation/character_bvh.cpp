#include "core/animation/character_bvh.h"

#include <charconv>
#include <cstdio>
#include <vector>

#include "core/animation/zxy_euler.h"

namespace motion {
namespace {

std::string formatted(const char* format, double a, double b, double c) {
  char line[160];
  std::snprintf(line, sizeof line, format, a, b, c);
  return line;
}

std::vector<std::size_t> children_of(const HumanoidRig& rig, std::size_t bone) {
  std::vector<std::size_t> children;
  for (std::size_t c = 0; c < rig.bones.size(); ++c)
    if (rig.bones[c].parent == static_cast<int>(bone)) children.push_back(c);
  return children;
}

// Writes `bone` and its subtree; `order` gets the bones in the file's channel order.
void write_bone(const HumanoidRig& rig, std::size_t bone, int depth, std::string& out,
                std::vector<std::size_t>& order) {
  const RigBone& b = rig.bones[bone];
  const std::string indent(static_cast<std::size_t>(2 * depth), ' ');
  const std::string inner = indent + "  ";
  order.push_back(bone);
  out += indent + (b.parent < 0 ? "ROOT " : "JOINT ") + b.name + "\n" + indent + "{\n";
  out += inner + formatted("OFFSET %.6f %.6f %.6f\n", b.rest_offset.x(), b.rest_offset.y(), b.rest_offset.z());
  out += inner + (b.translates ? "CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
                               : "CHANNELS 3 Zrotation Xrotation Yrotation\n");
  const std::vector<std::size_t> children = children_of(rig, bone);
  for (const std::size_t c : children) write_bone(rig, c, depth + 1, out, order);
  if (children.empty()) {
    out += inner + "End Site\n" + inner + "{\n";
    out += inner + formatted("  OFFSET %.6f %.6f %.6f\n", b.end_offset.x(), b.end_offset.y(), b.end_offset.z());
    out += inner + "}\n";
  }
  out += indent + "}\n";
}

// Appends `v` with 6 decimals and a separator (std::to_chars: no locale, no allocation).
void append_number(std::string& out, double v, char separator) {
  char text[48];
  const auto [end, error] = std::to_chars(text, text + sizeof text - 1, v == 0 ? 0.0 : v, std::chars_format::fixed, 6);
  std::size_t n = error == std::errc() ? static_cast<std::size_t>(end - text) : 0;
  text[n++] = separator;
  out.append(text, n);
}

}  // namespace

std::string write_character_bvh(const CharacterAnimation& a) {
  std::string out = "HIERARCHY\n";
  std::vector<std::size_t> order;
  write_bone(a.rig, 0, 0, out, order);
  char header[96];
  std::snprintf(header, sizeof header, "MOTION\nFrames: %lld\nFrame Time: %.9g\n", static_cast<long long>(a.frames),
                1.0 / a.frame_rate_hz);
  out += header;
  std::vector<Eigen::Vector3d> previous(a.rig.bones.size(), Eigen::Vector3d::Zero());
  out.reserve(out.size() + a.poses.size() * (order.size() + 3) * 3 * 12);
  for (const CharacterPose& pose : a.poses) {
    for (const std::size_t b : order) {
      if (a.rig.bones[b].translates)
        for (int i = 0; i < 3; ++i) append_number(out, pose.translation[b][i], ' ');
      Eigen::Vector3d angles = zxy_euler_degrees(pose.rotation[b]);
      for (int i = 0; i < 3; ++i) angles[i] = continued_angle_degrees(angles[i], previous[b][i]);
      previous[b] = angles;
      for (int i = 0; i < 3; ++i) append_number(out, angles[i], ' ');
    }
    out.back() = '\n';
  }
  return out;
}

}  // namespace motion
