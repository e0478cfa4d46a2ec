// Body-tracker point sets and their virtual markers (point_sets.h).
#include "core/mocap/naming/point_sets.h"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>

#include "core/io/comma_list.h"
#include "core/mocap/naming/markers.h"
#include "core/mocap/naming/subject_prefix.h"
#include "core/mocap/naming/tracker_repair.h"

namespace motion {
namespace {

using Eigen::Vector3d;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const std::vector<std::string> kKinectV2 = {
    "SpineBase",   "SpineMid",      "Neck",         "Head",       "ShoulderLeft", "ElbowLeft", "WristLeft",
    "HandLeft",    "ShoulderRight", "ElbowRight",   "WristRight", "HandRight",    "HipLeft",   "KneeLeft",
    "AnkleLeft",   "FootLeft",      "HipRight",     "KneeRight",  "AnkleRight",   "FootRight", "SpineShoulder",
    "HandTipLeft", "ThumbLeft",     "HandTipRight", "ThumbRight", "BOWL"};

const std::vector<std::string> kMediaPipePose = {"nose",
                                                 "left_eye_inner",
                                                 "left_eye",
                                                 "left_eye_outer",
                                                 "right_eye_inner",
                                                 "right_eye",
                                                 "right_eye_outer",
                                                 "left_ear",
                                                 "right_ear",
                                                 "mouth_left",
                                                 "mouth_right",
                                                 "left_shoulder",
                                                 "right_shoulder",
                                                 "left_elbow",
                                                 "right_elbow",
                                                 "left_wrist",
                                                 "right_wrist",
                                                 "left_pinky",
                                                 "right_pinky",
                                                 "left_index",
                                                 "right_index",
                                                 "left_thumb",
                                                 "right_thumb",
                                                 "left_hip",
                                                 "right_hip",
                                                 "left_knee",
                                                 "right_knee",
                                                 "left_ankle",
                                                 "right_ankle",
                                                 "left_heel",
                                                 "right_heel",
                                                 "left_foot_index",
                                                 "right_foot_index",
                                                 "BOWL"};

// The body points the virtual markers are placed from, in one frame.
struct BodyPoints {
  Vector3d head, neck_base, shoulder_l, shoulder_r, hip_l, hip_r, hand_l, hand_r, toe_l, toe_r, bowl;
};

// What each set needs, and how its joints give the body points.
struct SetRules {
  std::vector<std::string> required;
  BodyPoints (*points)(const std::function<Vector3d(const char*)>& joint,
                       const std::function<std::optional<Vector3d>(const char*)>& optional_joint);
};

BodyPoints kinect_points(const std::function<Vector3d(const char*)>& j,
                         const std::function<std::optional<Vector3d>(const char*)>&) {
  return {j("Head"),     j("SpineShoulder"), j("ShoulderLeft"), j("ShoulderRight"), j("HipLeft"), j("HipRight"),
          j("HandLeft"), j("HandRight"),     j("FootLeft"),     j("FootRight"),     j("BOWL")};
}

// The back of the hand from the wrist and, where the tracker has them, the index and pinky knuckles.
Vector3d hand_from(const Vector3d& wrist, const std::optional<Vector3d>& index, const std::optional<Vector3d>& pinky) {
  Vector3d sum = wrist;
  int n = 1;
  for (const auto& p : {index, pinky}) {
    if (p && p->allFinite()) sum += *p, ++n;
  }
  return sum / n;
}

BodyPoints mediapipe_points(const std::function<Vector3d(const char*)>& j,
                            const std::function<std::optional<Vector3d>(const char*)>& o) {
  const Vector3d shoulder_l = j("left_shoulder"), shoulder_r = j("right_shoulder");
  return {(j("left_ear") + j("right_ear")) / 2,
          (shoulder_l + shoulder_r) / 2,
          shoulder_l,
          shoulder_r,
          j("left_hip"),
          j("right_hip"),
          hand_from(j("left_wrist"), o("left_index"), o("left_pinky")),
          hand_from(j("right_wrist"), o("right_index"), o("right_pinky")),
          j("left_foot_index"),
          j("right_foot_index"),
          j("BOWL")};
}

const SetRules& rules(PointSet set) {
  static const SetRules kinect{{"Head", "SpineShoulder", "ShoulderLeft", "ShoulderRight", "HipLeft", "HipRight",
                                "HandLeft", "HandRight", "FootLeft", "FootRight", "BOWL"},
                               kinect_points};
  static const SetRules mediapipe{{"left_ear", "right_ear", "left_shoulder", "right_shoulder", "left_hip", "right_hip",
                                   "left_wrist", "right_wrist", "left_foot_index", "right_foot_index", "BOWL"},
                                  mediapipe_points};
  return set == PointSet::kKinectV2 ? kinect : mediapipe;
}

// The 16 canonical markers of one frame (kMarkerNames order) from its body points:
// offsets in the body frame (forward F, left L, up U), from anthropometric marker placement.
std::array<Vector3d, kMarkerCount> virtual_markers(const BodyPoints& b) {
  std::array<Vector3d, kMarkerCount> m;
  const Vector3d up(0, 0, 1);
  Vector3d left = b.shoulder_l - b.shoulder_r;
  left.z() = 0;
  const bool frame = left.allFinite() && left.norm() > 0.05;
  if (!frame) left = Vector3d::Constant(kNaN);
  left.normalize();
  const Vector3d forward = left.cross(up);
  const auto at = [&](const Vector3d& base, double f, double l, double u) {
    return Vector3d(base + f * forward + l * left + u * up);
  };
  const Vector3d hips_mid = (b.hip_l + b.hip_r) / 2;
  m[0] = at(b.head, 0.07, 0.07, 0.05);     // LFHD
  m[1] = at(b.head, 0.07, -0.07, 0.05);    // RFHD
  m[2] = at(b.head, -0.08, 0.06, 0.05);    // LBHD
  m[3] = at(b.head, -0.08, -0.06, 0.05);   // RBHD
  m[4] = at(b.neck_base, -0.06, 0, 0.02);  // C7
  m[5] = b.shoulder_l;
  m[6] = b.shoulder_r;
  m[7] = at(b.hip_l, 0.06, 0.03, 0.07);      // LASI
  m[8] = at(b.hip_r, 0.06, -0.03, 0.07);     // RASI
  m[9] = at(hips_mid, -0.09, 0.04, 0.09);    // LPSI
  m[10] = at(hips_mid, -0.09, -0.04, 0.09);  // RPSI
  m[11] = b.hand_l;
  m[12] = b.hand_r;
  m[13] = b.toe_l;
  m[14] = b.toe_r;
  m[15] = b.bowl;
  return m;
}

}  // namespace

std::map<std::string, int> tracker_point_columns(const Trial& t, PointSet set, const MarkerAliases& aliases) {
  const std::vector<std::string>& names = point_set_names(set);
  std::map<std::string, int> columns;
  for (int c = 0; c < t.markers(); ++c) {
    std::string name(strip_subject_prefix(t.marker_names[static_cast<std::size_t>(c)]));
    if (const auto alias = aliases.find(name); alias != aliases.end()) name = alias->second;
    if (std::find(names.begin(), names.end(), name) == names.end()) {
      throw std::invalid_argument("marker_names[" + std::to_string(c) + "]: '" + name.substr(0, 64) +
                                  "' is not a point of " + to_string(set) + " (" + join_list(names, ", ") + ")");
    }
    if (!columns.emplace(name, c).second) {
      throw std::invalid_argument("marker_names[" + std::to_string(c) + "]: '" + name + "' is listed twice");
    }
  }
  for (const std::string& need : rules(set).required) {
    if (!columns.count(need)) {
      throw std::invalid_argument("marker_names: " + to_string(set) + " needs '" + need +
                                  "' (the virtual markers are placed from " + join_list(rules(set).required, ", ") +
                                  ")");
    }
  }
  return columns;
}

PointSet parse_point_set(const std::string& name) {
  if (name.empty() || name == "markers") return PointSet::kMarkers;
  if (name == "kinect-v2") return PointSet::kKinectV2;
  if (name == "mediapipe-pose") return PointSet::kMediaPipePose;
  throw std::invalid_argument("unknown point set '" + name.substr(0, 64) + "' (markers, kinect-v2, mediapipe-pose)");
}

std::string to_string(PointSet set) {
  switch (set) {
    case PointSet::kKinectV2:
      return "kinect-v2";
    case PointSet::kMediaPipePose:
      return "mediapipe-pose";
    case PointSet::kMarkers:
      break;
  }
  return "markers";
}

const std::vector<std::string>& point_set_names(PointSet set) {
  static const std::vector<std::string> none;
  if (set == PointSet::kKinectV2) return kKinectV2;
  if (set == PointSet::kMediaPipePose) return kMediaPipePose;
  return none;
}

namespace {

// The virtual markers of every frame of `tracker` (already repaired), its points at `columns`.
Trial virtual_marker_trial(const Trial& tracker, PointSet set, const std::map<std::string, int>& columns) {
  Trial out = Trial::empty({kMarkerNames.begin(), kMarkerNames.end()}, tracker.frames, tracker.frame_rate_hz);
  out.id = tracker.id;
  out.labels = tracker.labels;
  const int width = tracker.markers() * 3;
  for (int64_t f = 0; f < tracker.frames; ++f) {
    const double* row = &tracker.positions[static_cast<std::size_t>(f * width)];
    const auto optional_joint = [&](const char* name) -> std::optional<Vector3d> {
      const auto it = columns.find(name);
      if (it == columns.end()) return std::nullopt;
      return Vector3d(row[3 * it->second], row[3 * it->second + 1], row[3 * it->second + 2]);
    };
    const auto joint = [&](const char* name) { return *optional_joint(name); };
    const std::array<Vector3d, kMarkerCount> m = virtual_markers(rules(set).points(joint, optional_joint));
    for (int k = 0; k < kMarkerCount; ++k)
      for (int a = 0; a < 3; ++a) out.positions[static_cast<std::size_t>((f * kMarkerCount + k) * 3 + a)] = m[k][a];
  }
  return out;
}

void check_tracker_trial(const Trial& tracker, PointSet set) {
  if (set == PointSet::kMarkers) throw std::invalid_argument("canonical_from_joints: markers are no tracker set");
  if (tracker.positions.size() != static_cast<std::size_t>(tracker.frames * tracker.markers() * 3)) {
    throw std::invalid_argument("positions: expected frames x points x 3 values");
  }
}

}  // namespace

Trial canonical_from_joints(const Trial& tracker, PointSet set, const MarkerAliases& aliases) {
  check_tracker_trial(tracker, set);
  const std::map<std::string, int> columns = tracker_point_columns(tracker, set, aliases);
  Trial repaired = tracker;
  repair_tracker_sequence(repaired, set, columns);
  return virtual_marker_trial(repaired, set, columns);
}

Trial canonical_from_joints(const Trial& chunk, PointSet set, TrackerRepair& repair) {
  check_tracker_trial(chunk, set);
  Trial repaired = chunk;
  repair.push(repaired);
  return virtual_marker_trial(repaired, set, repair.columns());
}

}  // namespace motion
