#include "tests/support/tracker_fixtures.h"

#include <Eigen/Core>

#include "core/mocap/naming/point_sets.h"

namespace motion::testing_support {

Trial kinect_joints_from_markers(const Trial& m) {
  const std::vector<std::string>& names = point_set_names(PointSet::kKinectV2);
  Trial t = Trial::empty(names, m.frames, m.frame_rate_hz);
  t.id = m.id;
  t.labels = m.labels;
  const auto column = [&](const char* n) { return t.required_marker_index(n); };
  for (int64_t f = 0; f < m.frames; ++f) {
    const auto marker = [&](const char* n) {
      const int64_t i = m.required_marker_index(n);
      return Eigen::Vector3d(m.at(f, i, 0), m.at(f, i, 1), m.at(f, i, 2));
    };
    const Eigen::Vector3d up(0, 0, 1);
    const Eigen::Vector3d head = (marker("LFHD") + marker("RFHD") + marker("LBHD") + marker("RBHD")) / 4 - 0.05 * up;
    const Eigen::Vector3d hip_l = (marker("LASI") + marker("LPSI")) / 2 - 0.08 * up;
    const Eigen::Vector3d hip_r = (marker("RASI") + marker("RPSI")) / 2 - 0.08 * up;
    const std::vector<std::pair<const char*, Eigen::Vector3d>> joints = {{"Head", head},
                                                                         {"SpineShoulder", marker("C7")},
                                                                         {"ShoulderLeft", marker("LSHO")},
                                                                         {"ShoulderRight", marker("RSHO")},
                                                                         {"HipLeft", hip_l},
                                                                         {"HipRight", hip_r},
                                                                         {"SpineBase", (hip_l + hip_r) / 2},
                                                                         {"HandLeft", marker("LHND")},
                                                                         {"HandRight", marker("RHND")},
                                                                         {"FootLeft", marker("LTOE")},
                                                                         {"FootRight", marker("RTOE")},
                                                                         {"BOWL", marker("BOWL")}};
    for (const auto& [name, p] : joints)
      for (int a = 0; a < 3; ++a) t.at(f, column(name), a) = p[a];
  }
  return t;
}

Trial mediapipe_landmarks_from_markers(const Trial& m) {
  const Trial k = kinect_joints_from_markers(m);
  const std::vector<std::string>& names = point_set_names(PointSet::kMediaPipePose);
  Trial t = Trial::empty(names, m.frames, m.frame_rate_hz);
  t.id = m.id;
  t.labels = m.labels;
  for (int64_t f = 0; f < m.frames; ++f) {
    const auto joint = [&](const char* n) {
      const int64_t i = k.required_marker_index(n);
      return Eigen::Vector3d(k.at(f, i, 0), k.at(f, i, 1), k.at(f, i, 2));
    };
    const Eigen::Vector3d left = (joint("ShoulderLeft") - joint("ShoulderRight")).normalized();
    const std::vector<std::pair<const char*, Eigen::Vector3d>> landmarks = {{"left_ear", joint("Head") + 0.07 * left},
                                                                            {"right_ear", joint("Head") - 0.07 * left},
                                                                            {"left_shoulder", joint("ShoulderLeft")},
                                                                            {"right_shoulder", joint("ShoulderRight")},
                                                                            {"left_hip", joint("HipLeft")},
                                                                            {"right_hip", joint("HipRight")},
                                                                            {"left_wrist", joint("HandLeft")},
                                                                            {"right_wrist", joint("HandRight")},
                                                                            {"left_index", joint("HandLeft")},
                                                                            {"right_index", joint("HandRight")},
                                                                            {"left_pinky", joint("HandLeft")},
                                                                            {"right_pinky", joint("HandRight")},
                                                                            {"left_foot_index", joint("FootLeft")},
                                                                            {"right_foot_index", joint("FootRight")},
                                                                            {"BOWL", joint("BOWL")}};
    for (const auto& [name, p] : landmarks)
      for (int a = 0; a < 3; ++a) t.at(f, t.required_marker_index(name), a) = p[a];
  }
  return t;
}

}  // namespace motion::testing_support
