// The skeleton solver: on simulated study trials the markers it places are
// within 2 cm RMS of the visible ones, its segment lengths are constant, the
// elbows and knees bend the anatomical way; the hip joint centres follow
// Harrington's regression; bad trials are refused.
#include "core/mocap/skeleton/skeleton.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/mocap/naming/markers.h"
#include "core/sim/corpus.h"

namespace motion {
namespace {

using Eigen::Vector3d;

const std::vector<std::string> kVisible = {"LFHD", "RFHD", "LBHD", "RBHD", "C7",  "LSHO",
                                           "RSHO", "LHND", "RHND", "LTOE", "RTOE"};

std::vector<Trial> simulated_trials(std::size_t count) {
  sim::SimulatorConfig config;
  config.participants = 2;
  config.trial_limit = count;
  config.threads = 1;
  config.missing_c7_trials = 0;
  const sim::CorpusPlan plan = sim::plan_corpus(config);
  std::vector<Trial> trials;
  for (std::size_t i = 0; i < count; i += 1)
    trials.push_back(sim::simulate_corpus_trial(plan, i * 5 % plan.trials.size()));
  return trials;
}

Vector3d joint(const Skeleton& s, int64_t f, Joint j) {
  return s.joints[static_cast<std::size_t>(f)][static_cast<std::size_t>(static_cast<int>(j))];
}

Vector3d marker(const Skeleton& s, int64_t f, const std::string& name) {
  const int64_t m = s.markers.marker_index(name);
  return {s.markers.at(f, m, 0), s.markers.at(f, m, 1), s.markers.at(f, m, 2)};
}

TEST(SkeletonTest, VisibleMarkersAreWithin2cmRmsOnSimulatedTrials) {
  std::map<std::string, double> worst;
  for (const Trial& t : simulated_trials(12)) {
    SCOPED_TRACE(t.id);
    const Skeleton s = fit_skeleton(t);
    for (const std::string& m : kVisible) {
      const double rms = marker_rms(s, t, m);
      ASSERT_FALSE(std::isnan(rms)) << m;
      EXPECT_LT(rms, 0.02) << m;
      worst[m] = std::max(worst[m], rms);
    }
  }
  for (const auto& [m, rms] : worst) std::printf("worst RMS %-4s %.2f mm\n", m.c_str(), rms * 1000);
}

TEST(SkeletonTest, SegmentLengthsAreConstantAndLimbsBendTheAnatomicalWay) {
  const Trial t = simulated_trials(1).front();
  const Skeleton s = fit_skeleton(t);
  const SkeletonLengths& l = s.lengths;
  int64_t fitted = 0;
  for (int64_t f = 0; f < s.frames; ++f) {
    if (std::isnan(joint(s, f, Joint::kPelvis).x())) continue;
    ++fitted;
    const auto length = [&](Joint a, Joint b) { return (joint(s, f, a) - joint(s, f, b)).norm(); };
    ASSERT_NEAR(length(Joint::kLumbar, Joint::kThorax), l.spine, 1e-9);
    ASSERT_NEAR(length(Joint::kNeck, Joint::kHead), l.neck, 1e-9);
    for (int side = 0; side < 2; ++side) {
      const bool left = side == 0;
      const auto sd = static_cast<std::size_t>(side);
      const Joint shoulder = left ? Joint::kLeftShoulder : Joint::kRightShoulder;
      const Joint elbow = left ? Joint::kLeftElbow : Joint::kRightElbow;
      const Joint hand = left ? Joint::kLeftHand : Joint::kRightHand;
      const Joint hip = left ? Joint::kLeftHip : Joint::kRightHip;
      const Joint knee = left ? Joint::kLeftKnee : Joint::kRightKnee;
      const Joint ankle = left ? Joint::kLeftAnkle : Joint::kRightAnkle;
      const Joint toe = left ? Joint::kLeftToe : Joint::kRightToe;
      ASSERT_NEAR(length(shoulder, elbow), l.upper_arm[sd], 1e-9);
      ASSERT_NEAR(length(elbow, hand), l.forearm[sd], 1e-9);
      ASSERT_NEAR(length(hip, knee), l.thigh[sd], 1e-9);
      ASSERT_NEAR(length(knee, ankle), l.shank[sd], 1e-9);
      ASSERT_NEAR(length(ankle, toe), l.foot[sd], 1e-9);
      // The knee is in front of the hip-ankle line (pelvis forward: from the
      // mid-PSIS to the mid-ASIS); the elbow off the shoulder-hand line
      // towards the back, the outside and below (thorax frame: y from RSHO to
      // LSHO, z along the spine).
      const Vector3d forward =
          marker(s, f, "LASI") + marker(s, f, "RASI") - marker(s, f, "LPSI") - marker(s, f, "RPSI");
      const Vector3d leg_mid = 0.5 * (joint(s, f, hip) + joint(s, f, ankle));
      EXPECT_GT((joint(s, f, knee) - leg_mid).dot(forward), -1e-9) << f;
      const Vector3d y = (marker(s, f, "LSHO") - marker(s, f, "RSHO")).normalized();
      const Vector3d z = (joint(s, f, Joint::kThorax) - joint(s, f, Joint::kLumbar)).normalized();
      const Vector3d pole = -y.cross(z) + (left ? 0.5 : -0.5) * y - 0.5 * z;
      const Vector3d arm_mid = 0.5 * (joint(s, f, shoulder) + joint(s, f, hand));
      EXPECT_GT((joint(s, f, elbow) - arm_mid).dot(pole), -1e-9) << f;
    }
  }
  EXPECT_GT(fitted, t.frames * 9 / 10);
  // Human proportions for the simulated participant.
  EXPECT_GT(l.spine, 0.3);
  EXPECT_LT(l.spine, 0.7);
  for (int side = 0; side < 2; ++side) {
    const auto sd = static_cast<std::size_t>(side);
    EXPECT_GT(l.thigh[sd] + l.shank[sd], 0.6);
    EXPECT_LT(l.thigh[sd] + l.shank[sd], 1.1);
    EXPECT_GT(l.upper_arm[sd] + l.forearm[sd], 0.45);
    EXPECT_LT(l.upper_arm[sd] + l.forearm[sd], 0.9);
  }
}

// A standing figure built by hand: the pelvis quadrilateral of width PW and
// depth PD facing +x, trunk, head, arms and feet still.
Trial standing_figure(double pw, double pd, int64_t frames) {
  std::vector<std::string> names(kMarkerNames.begin(), kMarkerNames.end());
  Trial t = Trial::empty(names, frames, 100);
  const std::map<std::string, Vector3d> at = {
      {"LASI", {0.0, pw / 2, 1.0}},   {"RASI", {0.0, -pw / 2, 1.0}}, {"LPSI", {-pd, 0.05, 1.0}},
      {"RPSI", {-pd, -0.05, 1.0}},    {"C7", {-0.08, 0, 1.5}},       {"LSHO", {-0.02, 0.19, 1.45}},
      {"RSHO", {-0.02, -0.19, 1.45}}, {"LFHD", {0.08, 0.06, 1.68}},  {"RFHD", {0.08, -0.06, 1.68}},
      {"LBHD", {-0.1, 0.06, 1.66}},   {"RBHD", {-0.1, -0.06, 1.66}}, {"LHND", {0.0, 0.25, 0.85}},
      {"RHND", {0.0, -0.25, 0.85}},   {"LTOE", {0.15, 0.12, 0.03}},  {"RTOE", {0.15, -0.12, 0.03}},
      {"BOWL", {0.5, 0.0, 0.8}}};
  for (int64_t f = 0; f < frames; ++f) {
    for (const auto& [name, p] : at) {
      const double sway = 0.002 * std::sin(0.3 * static_cast<double>(f));  // a little head nodding
      const bool head = name.find("HD") != std::string::npos;
      for (int a = 0; a < 3; ++a) t.at(f, t.marker_index(name), a) = p[a] + (head && a == 0 ? sway : 0.0);
    }
  }
  return t;
}

// Flexion at a two-bone joint, degrees from straight.
double flexion_deg(const Skeleton& s, int64_t f, Joint root, Joint middle, Joint end) {
  const Vector3d a = joint(s, f, root) - joint(s, f, middle), b = joint(s, f, end) - joint(s, f, middle);
  return 180 - std::acos(std::clamp(a.dot(b) / (a.norm() * b.norm()), -1.0, 1.0)) * 180 / M_PI;
}

TEST(SkeletonTest, ElbowsAndKneesStayWithinTheirFlexionLimits) {
  Trial t = simulated_trials(1).front();
  // The left hand marker pulled onto the left shoulder for 20 frames: an elbow folded past 150 degrees.
  const int64_t hand = t.marker_index("LHND"), shoulder = t.marker_index("LSHO");
  for (int64_t f = 200; f < 220; ++f)
    for (int a = 0; a < 3; ++a)
      t.positions[static_cast<std::size_t>((f * t.markers() + hand) * 3 + a)] =
          t.at(f, shoulder, a) + (a == 2 ? -0.03 : 0.0);
  const Skeleton s = fit_skeleton(t);
  double elbow_max = 0, knee_max = 0;
  for (int64_t f = 0; f < s.frames; ++f) {
    if (std::isnan(joint(s, f, Joint::kPelvis).x())) continue;
    for (int side = 0; side < 2; ++side) {
      const bool left = side == 0;
      elbow_max = std::max(elbow_max, flexion_deg(s, f, left ? Joint::kLeftShoulder : Joint::kRightShoulder,
                                                  left ? Joint::kLeftElbow : Joint::kRightElbow,
                                                  left ? Joint::kLeftHand : Joint::kRightHand));
      knee_max = std::max(knee_max, flexion_deg(s, f, left ? Joint::kLeftHip : Joint::kRightHip,
                                                left ? Joint::kLeftKnee : Joint::kRightKnee,
                                                left ? Joint::kLeftAnkle : Joint::kRightAnkle));
    }
  }
  EXPECT_NEAR(elbow_max, 150, 1e-6) << "the folded elbow stops at its limit";
  EXPECT_LE(knee_max, 135 + 1e-6);
  // There the hand is short of its marker; elsewhere it is on it.
  EXPECT_GT(
      (joint(s, 210, Joint::kLeftHand) - Vector3d(t.at(210, hand, 0), t.at(210, hand, 1), t.at(210, hand, 2))).norm(),
      0.01);
  EXPECT_LT(
      (joint(s, 100, Joint::kLeftHand) - Vector3d(t.at(100, hand, 0), t.at(100, hand, 1), t.at(100, hand, 2))).norm(),
      1e-9);
}

TEST(SkeletonTest, HipJointCentresFollowHarringtonsRegression) {
  const double pw = 0.25, pd = 0.16;
  const Skeleton s = fit_skeleton(standing_figure(pw, pd, 20));
  EXPECT_NEAR(s.lengths.pelvis_width, pw, 1e-12);
  EXPECT_NEAR(s.lengths.pelvis_depth, pd, 1e-12);
  // The pelvis frame here: origin (0, 0, 1), x forward, y left, z up.
  const double x = -0.24 * pd - 0.0099, y = 0.33 * pw + 0.0073, z = -0.30 * pw - 0.0109;
  const Vector3d expected(x, y, 1.0 + z);
  const Vector3d left = joint(s, 0, Joint::kLeftHip), right = joint(s, 0, Joint::kRightHip);
  EXPECT_NEAR((left - expected).norm(), 0.0, 1e-9) << left.transpose() << " vs " << expected.transpose();
  EXPECT_NEAR((right - Vector3d(expected.x(), -y, expected.z())).norm(), 0.0, 1e-9);
}

TEST(SkeletonTest, FramesMissingAMarkerHaveNoSkeleton) {
  Trial t = standing_figure(0.25, 0.16, 100);
  const int64_t c7 = t.marker_index("C7");
  for (int64_t f = 40; f < 80; ++f)  // 0.4 s: longer than the gap filling bridges
    for (int a = 0; a < 3; ++a) t.at(f, c7, a) = std::nan("");
  t.at(10, t.marker_index("LTOE"), 2) = std::nan("");  // one short gap: filled
  const Skeleton s = fit_skeleton(t);
  EXPECT_TRUE(std::isnan(joint(s, 50, Joint::kThorax).x()));
  EXPECT_FALSE(s.markers.present(50, s.markers.marker_index("LHND")));
  EXPECT_FALSE(std::isnan(joint(s, 10, Joint::kLeftToe).x()));
  EXPECT_LT(marker_rms(s, t, "LTOE"), 1e-9);
}

TEST(SkeletonTest, TrialsWithoutTheBodyMarkersAreRefused) {
  Trial t = standing_figure(0.25, 0.16, 5);
  Trial renamed = t;
  renamed.marker_names[t.marker_index("LASI")] = "L.ASIS";
  EXPECT_THROW(fit_skeleton(renamed), std::invalid_argument);
  Trial no_head = t;
  for (int64_t f = 0; f < t.frames; ++f) no_head.at(f, t.marker_index("RBHD"), 0) = std::nan("");
  EXPECT_THROW(fit_skeleton(no_head), std::invalid_argument);
  EXPECT_THROW(marker_rms(fit_skeleton(t), t, "XXXX"), std::invalid_argument);
}

}  // namespace
}  // namespace motion
