#include "core/sim/body_kinematics.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace motion::sim {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kDeg = std::numbers::pi / 180.0;

Matrix3d rot_z(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Matrix3d r;
  r << c, -s, 0, s, c, 0, 0, 0, 1;
  return r;
}
Matrix3d rot_y(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Matrix3d r;
  r << c, 0, s, 0, 1, 0, -s, 0, c;
  return r;
}
Matrix3d rot_x(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Matrix3d r;
  r << 1, 0, 0, 0, c, -s, 0, s, c;
  return r;
}

double bump(double u) {  // sin^2(pi u) on [0, 1]: zero value and slope at both ends
  if (u <= 0.0 || u >= 1.0) return 0.0;
  const double s = std::sin(std::numbers::pi * u);
  return s * s;
}

int hand_index(Hand h) { return h == Hand::kLeft ? 0 : 1; }
double hand_side(Hand h) { return h == Hand::kLeft ? 1.0 : -1.0; }  // +y is the left

// Hand marker relative to its rim grasp point: outside the rim and above it
// (the back of the hand over the fingers that hold the rim).
constexpr double kHandOutward = 0.015;
constexpr double kHandAbove = 0.035;

}  // namespace

BodyKinematics::BodyKinematics(const Participant& participant, const TrialPlan& plan) : p_(participant), plan_(plan) {}

RigidPose BodyKinematics::bowl(double t) const {
  const Scene& sc = plan_.scene;
  const double sl = plan_.lift.value(t), scar = plan_.carry.value(t), sp = plan_.place.value(t);
  const double alpha = sc.alpha_start + sc.turn * scar;
  const double rho = sc.rho_start + (sc.rho_end - sc.rho_start) * scar - plan_.closeness * 4.0 * scar * (1.0 - scar);
  const Vector2d centre = sc.walk_m() > 0 ? Vector2d(sc.pivot + scar * (sc.pivot_end - sc.pivot)) : sc.pivot;
  const double table = sc.start_height + (sc.end_height - sc.start_height) * scar;
  RigidPose pose;
  pose.origin = Vector3d(centre.x() + rho * std::cos(alpha), centre.y() + rho * std::sin(alpha),
                         table + plan_.lift_height * (sl - sp));
  const double tilt = plan_.tilt * 4.0 * scar * (1.0 - scar);
  const Vector3d axis(std::cos(plan_.tilt_axis_angle), std::sin(plan_.tilt_axis_angle), 0.0);
  pose.rotation = rot_z(plan_.bowl_yaw0 + sc.turn * scar) * Eigen::AngleAxisd(tilt, axis).toRotationMatrix();
  return pose;
}

Vector3d BodyKinematics::bowl_local_grasp(Hand h) const {
  const double a = plan_.hands[static_cast<std::size_t>(hand_index(h))].grasp_angle;
  const double r = plan_.bowl_radius + kHandOutward;
  return Vector3d(r * std::cos(a), r * std::sin(a), plan_.bowl_height + kHandAbove);
}

Vector3d BodyKinematics::grasp_point(Hand h, double t) const { return bowl(t).apply(bowl_local_grasp(h)); }

bool BodyKinematics::holds(Hand h, double t) const {
  const HandPlan& hp = plan_.hands[static_cast<std::size_t>(hand_index(h))];
  return hp.used && t >= hp.contact && t <= hp.release;
}

Vector2d BodyKinematics::pivot(double t) const {
  const Scene& sc = plan_.scene;
  if (!(sc.walk_m() > 0)) return sc.pivot;
  return sc.pivot + plan_.pelvis_carry.value(t) * (sc.pivot_end - sc.pivot);
}

double BodyKinematics::trunk_yaw(double t) const {
  const Scene& sc = plan_.scene;
  return sc.heading0 + (sc.alpha_start - sc.heading0) * plan_.trunk_turn.value(t) + sc.turn * plan_.carry.value(t) +
         plan_.grip_yaw * plan_.grip_state.value(t);
}

double BodyKinematics::pelvis_yaw(double t) const {
  const Scene& sc = plan_.scene;
  const double at_grasp = sc.heading0 + plan_.pelvis_share * (sc.alpha_start - sc.heading0);
  const double final_heading = sc.alpha_start + sc.turn;
  return sc.heading0 + plan_.pelvis_share * (sc.alpha_start - sc.heading0) * plan_.pelvis_turn.value(t) +
         (final_heading - at_grasp) * plan_.pelvis_carry.value(t);
}

double BodyKinematics::flexion(double t) const { return plan_.flexion0 + plan_.flexion.value(t); }

Vector2d BodyKinematics::sway(double t) const {
  const auto& s = plan_.sway_phase;
  const double w = 2.0 * std::numbers::pi;
  return plan_.sway_m * Vector2d(std::sin(w * s[0] * t + s[1]), 0.7 * std::sin(w * s[2] * t + s[3]));
}

void BodyKinematics::foot(int f, double t, Vector2d& position, double& yaw, double& lift) const {
  position = plan_.foot_start[static_cast<std::size_t>(f)];
  yaw = plan_.foot_yaw_start[static_cast<std::size_t>(f)];
  lift = 0.0;
  static const BetaBell kMinimumJerk;
  for (const FootStep& s : plan_.steps) {
    if (s.foot != f) continue;
    if (t >= s.end) {
      position = s.to;
      yaw = s.yaw_to;
      continue;
    }
    if (t > s.start) {
      const double u = (t - s.start) / (s.end - s.start);
      const double k = kMinimumJerk.progress(u);
      position = s.from + k * (s.to - s.from);
      yaw = s.yaw_from + k * (s.yaw_to - s.yaw_from);
      lift = s.height * bump(u);
    }
    break;
  }
}

Vector3d BodyKinematics::toe(int f, double t) const {
  Vector2d pos;
  double yaw = 0, lift = 0;
  foot(f, t, pos, yaw, lift);
  return Vector3d(pos.x() + p_.body.toe_forward * std::cos(yaw), pos.y() + p_.body.toe_forward * std::sin(yaw),
                  p_.body.toe_height + lift);
}

RigidPose BodyKinematics::pelvis(double t, double flex) const {
  const Anthropometry& b = p_.body;
  const double yaw = pelvis_yaw(t);
  const Vector2d stand = pivot(t);
  Vector2d xy = stand + sway(t) - 0.06 * b.stature * std::sin(flex) * Vector2d(std::cos(yaw), std::sin(yaw));
  double z = b.hip_height - 0.15 * b.stature * (1.0 - std::cos(flex));
  // Weight shift over the stance foot and a slight dip while a foot swings.
  for (const FootStep& s : plan_.steps) {
    if (t <= s.start || t >= s.end) continue;
    const double u = (t - s.start) / (s.end - s.start);
    Vector2d stance;
    double yaw_unused = 0, lift_unused = 0;
    foot(1 - s.foot, t, stance, yaw_unused, lift_unused);
    xy += 0.3 * (stance - stand) * bump(u);
    z -= 0.008 * bump(u);
  }
  RigidPose pose;
  pose.origin = Vector3d(xy.x(), xy.y(), z);
  pose.rotation = rot_z(yaw) * rot_y(0.3 * flex);
  return pose;
}

RigidPose BodyKinematics::trunk(double t, double flex) const {
  const Anthropometry& b = p_.body;
  const RigidPose pel = pelvis(t, flex);
  RigidPose pose;
  pose.origin = pel.apply(Vector3d(-0.01 * b.stature, 0.0, b.lumbar_height - b.hip_height));
  const double lean = -plan_.grip_lean * plan_.grip_state.value(t);
  pose.rotation = rot_z(trunk_yaw(t)) * rot_y(flex) * rot_x(lean);
  return pose;
}

Vector3d BodyKinematics::shoulder(Hand h, double t, double flex) const {
  const Anthropometry& b = p_.body;
  return trunk(t, flex).apply(
      Vector3d(0.0, hand_side(h) * 0.5 * b.shoulder_width, b.shoulder_height - b.lumbar_height));
}

Vector3d BodyKinematics::rest_hand(Hand h, double t) const {
  const Anthropometry& b = p_.body;
  const double yaw = trunk_yaw(t);
  // Arm swing with the steps: the hand opposite the stepping foot swings
  // forward, the other one a little back.
  double swing = 0;
  const double swing_m = plan_.hands[static_cast<std::size_t>(hand_index(h))].swing_m;
  for (const FootStep& s : plan_.steps) {
    if (t <= s.start || t >= s.end) continue;
    const bool opposite = (s.foot == 0) == (h == Hand::kRight);
    swing += (opposite ? 1.0 : -0.5) * swing_m * bump((t - s.start) / (s.end - s.start));
  }
  const Vector2d offset(0.02 * b.stature + swing, hand_side(h) * 0.022 * b.stature);
  return shoulder(h, t) + Vector3d(std::cos(yaw) * offset.x() - std::sin(yaw) * offset.y(),
                                   std::sin(yaw) * offset.x() + std::cos(yaw) * offset.y(), -b.hand_drop);
}

Vector3d BodyKinematics::hand(Hand h, double t) const {
  const HandPlan& hp = plan_.hands[static_cast<std::size_t>(hand_index(h))];
  if (!hp.used || t <= hp.approach_start || t >= hp.retreat_end) return rest_hand(h, t);
  if (t >= hp.contact && t <= hp.release) return grasp_point(h, t);
  const bool approaching = t < hp.contact;
  const double s = std::clamp(approaching ? hp.approach.value(t) : hp.retreat.value(t), 0.0, 1.0);
  const Vector3d rest = rest_hand(h, t), grasp = grasp_point(h, t);
  const Vector3d from = approaching ? rest : grasp, to = approaching ? grasp : rest;
  return from + s * (to - from) + Vector3d(0.0, 0.0, hp.arc_m * 4.0 * s * (1.0 - s));
}

bool BodyKinematics::within_reach(Hand h, double t, const Vector3d& target, double flex, double fraction) const {
  return (target - shoulder(h, t, flex)).norm() <= fraction * p_.body.arm_reach;
}

double BodyKinematics::required_flexion(Hand h, double t, const Vector3d& target, double fraction) const {
  const double limit = fraction * p_.body.arm_reach;
  auto distance = [&](double f) { return (target - shoulder(h, t, f)).norm(); };
  const double max_flex = 60.0 * kDeg;
  if (distance(0.0) <= limit) return 0.0;
  if (distance(max_flex) > limit) return max_flex;
  double lo = 0.0, hi = max_flex;
  for (int i = 0; i < 16; ++i) {  // to 60 deg / 2^16
    const double mid = 0.5 * (lo + hi);
    if (distance(mid) > limit)
      lo = mid;
    else
      hi = mid;
  }
  return hi;
}

// Yaw leads the trunk towards the gaze direction (at most ~55 deg relative
// to the trunk), pitch looks down at the bowl.
RigidPose BodyKinematics::head(double t, double flex) const {
  const Anthropometry& b = p_.body;
  const Scene& sc = plan_.scene;
  const double trunk_heading = trunk_yaw(t);
  const double gaze =
      sc.heading0 + (sc.alpha_start - sc.heading0) * plan_.head_turn.value(t) + sc.turn * plan_.head_carry.value(t);
  const double limit = 55.0 * kDeg;
  const double head_yaw = trunk_heading + limit * std::tanh((gaze - trunk_heading) / limit);
  const double head_pitch = plan_.head_pitch0 + plan_.head_pitch.value(t) + 0.35 * flex;
  RigidPose head;
  head.origin = trunk(t, flex).apply(Vector3d(-0.01 * b.stature, 0.0, b.neck_height - b.lumbar_height));
  head.rotation = rot_z(head_yaw) * rot_y(head_pitch);
  return head;
}

MarkerFrame BodyKinematics::markers(double t) const {
  const Anthropometry& b = p_.body;
  MarkerFrame m;
  const double flex = flexion(t);
  const RigidPose pel = pelvis(t, flex);
  const RigidPose tr = trunk(t, flex);
  const RigidPose head = this->head(t, flex);
  m[0] = head.apply(Vector3d(b.head_front, b.head_half_width, b.head_up));                // LFHD
  m[1] = head.apply(Vector3d(b.head_front, -b.head_half_width, b.head_up));               // RFHD
  m[2] = head.apply(Vector3d(-b.head_back, 0.9 * b.head_half_width, 0.95 * b.head_up));   // LBHD
  m[3] = head.apply(Vector3d(-b.head_back, -0.9 * b.head_half_width, 0.95 * b.head_up));  // RBHD

  m[4] = tr.apply(Vector3d(-b.c7_depth, 0.0, b.c7_height - b.lumbar_height));                    // C7
  m[5] = tr.apply(Vector3d(0.0, 0.5 * b.shoulder_width, b.shoulder_height - b.lumbar_height));   // LSHO
  m[6] = tr.apply(Vector3d(0.0, -0.5 * b.shoulder_width, b.shoulder_height - b.lumbar_height));  // RSHO

  m[7] = pel.apply(Vector3d(b.asis_forward, 0.5 * b.asis_width, b.asis_up));   // LASI
  m[8] = pel.apply(Vector3d(b.asis_forward, -0.5 * b.asis_width, b.asis_up));  // RASI
  m[9] = pel.apply(Vector3d(-b.psis_back, 0.5 * b.psis_width, b.psis_up));     // LPSI
  m[10] = pel.apply(Vector3d(-b.psis_back, -0.5 * b.psis_width, b.psis_up));   // RPSI

  m[11] = hand(Hand::kLeft, t);   // LHND
  m[12] = hand(Hand::kRight, t);  // RHND
  // Soft tissue: the acromion markers ride up and inwards on the skin as the
  // arm is raised, by up to soft_tissue_m at full elevation.
  const Vector3d across = (m[6] - m[5]).normalized();  // left to right shoulder
  for (int side = 0; side < 2; ++side) {
    Vector3d& marker = m[static_cast<std::size_t>(5 + side)];
    const Vector3d to_hand = m[static_cast<std::size_t>(11 + side)] - marker;
    const double elevation = 0.5 * (1.0 + to_hand.z() / std::max(1e-9, to_hand.norm()));  // 0 hanging, 1 overhead
    const Vector3d inwards = side == 0 ? across : Vector3d(-across);
    marker += plan_.soft_tissue_m * elevation * (Vector3d::UnitZ() + 0.4 * inwards);
  }
  m[13] = toe(0, t);  // LTOE
  m[14] = toe(1, t);  // RTOE

  const double a = plan_.marker_angle;
  m[15] = bowl(t).apply(
      Vector3d(plan_.bowl_radius * std::cos(a), plan_.bowl_radius * std::sin(a), plan_.bowl_height + 0.005));  // BOWL
  return m;
}

}  // namespace motion::sim
