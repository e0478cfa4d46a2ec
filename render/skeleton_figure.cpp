#include "render/skeleton_figure.h"

#include <stdexcept>

namespace motion::render {

FigureDraw parse_figure_draw(const std::string& name) {
  if (name == "markers") return FigureDraw::kMarkers;
  if (name == "skeleton") return FigureDraw::kSkeleton;
  if (name == "both") return FigureDraw::kBoth;
  throw std::invalid_argument("unknown --draw '" + name + "' (use markers, skeleton or both)");
}

const char* figure_draw_name(FigureDraw draw) {
  switch (draw) {
    case FigureDraw::kMarkers:
      return "markers";
    case FigureDraw::kSkeleton:
      return "skeleton";
    case FigureDraw::kBoth:
      return "both";
  }
  return "markers";
}

const std::vector<std::pair<Joint, Joint>>& skeleton_bones() {
  using J = Joint;
  static const std::vector<std::pair<Joint, Joint>> bones = {
      {J::kPelvis, J::kLeftHip},
      {J::kPelvis, J::kRightHip},
      {J::kPelvis, J::kLumbar},
      {J::kLumbar, J::kThorax},
      {J::kThorax, J::kNeck},
      {J::kNeck, J::kHead},
      {J::kThorax, J::kLeftShoulder},
      {J::kLeftShoulder, J::kLeftElbow},
      {J::kLeftElbow, J::kLeftHand},
      {J::kThorax, J::kRightShoulder},
      {J::kRightShoulder, J::kRightElbow},
      {J::kRightElbow, J::kRightHand},
      {J::kLeftHip, J::kLeftKnee},
      {J::kLeftKnee, J::kLeftAnkle},
      {J::kLeftAnkle, J::kLeftToe},
      {J::kRightHip, J::kRightKnee},
      {J::kRightKnee, J::kRightAnkle},
      {J::kRightAnkle, J::kRightToe},
  };
  return bones;
}

SkeletonFigure skeleton_figure(const Skeleton& skeleton, int64_t frame) {
  if (frame < 0 || frame >= static_cast<int64_t>(skeleton.joints.size()))
    throw std::out_of_range("skeleton frame " + std::to_string(frame) + " is outside 0 .. " +
                            std::to_string(static_cast<int64_t>(skeleton.joints.size()) - 1));
  const auto& joints = skeleton.joints[static_cast<std::size_t>(frame)];
  SkeletonFigure figure;
  for (const Eigen::Vector3d& j : joints)
    if (!j.allFinite()) return figure;
  figure.joints.assign(joints.begin(), joints.end());
  const auto at = [&](Joint j) { return joints[static_cast<std::size_t>(static_cast<int>(j))]; };
  for (const auto& [a, b] : skeleton_bones()) figure.bones.push_back({at(a), at(b)});
  return figure;
}

}  // namespace motion::render
