#include "core/sim/tracker_joints.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

namespace motion::sim {
namespace {

using Eigen::Vector3d;

constexpr double kUpperArm = 0.186, kForearm = 0.146, kHandLength = 0.108;
constexpr double kThigh = 0.245, kShank = 0.246, kAnkleHeight = 0.039;
constexpr double kHipLateralOfAsis = 0.36;

// The middle joint of a limb from `root` to `end` on segments l1 and l2, bent towards `pole`; on the line
// (at l1) when the end is out of reach.
Vector3d middle_joint(const Vector3d& root, const Vector3d& end, double l1, double l2, const Vector3d& pole) {
  const Vector3d d = end - root;
  const double r = std::clamp(d.norm(), std::abs(l1 - l2) + 1e-9, l1 + l2);
  const Vector3d u = d.norm() > 1e-12 ? Vector3d(d.normalized()) : Vector3d(-Vector3d::UnitZ());
  Vector3d side = pole - pole.dot(u) * u;
  side = side.norm() > 1e-9 ? Vector3d(side.normalized()) : u.unitOrthogonal();
  const double along = (l1 * l1 + r * r - l2 * l2) / (2 * r);
  return root + along * u + std::sqrt(std::max(0.0, l1 * l1 - along * along)) * side;
}

// One side's arm: shoulder, elbow, wrist and the points of the hand.
struct Arm {
  Vector3d shoulder, elbow, wrist, hand, tip, thumb, index, pinky;
};

Arm arm(const BodyKinematics& body, double stature, Hand h, double t, const RigidPose& trunk) {
  Arm a;
  a.shoulder = body.shoulder(h, t);
  const Vector3d marker = body.hand(h, t);  // the back-of-hand marker, 0.04 H beyond the wrist
  const Vector3d forward = trunk.rotation.col(0), left = trunk.rotation.col(1);
  const double side = h == Hand::kLeft ? 1.0 : -1.0;
  a.elbow = middle_joint(a.shoulder, marker, kUpperArm * stature, (kForearm + 0.04) * stature,
                         -Vector3d::UnitZ() - 0.5 * forward + 0.3 * side * left);
  const Vector3d along = (marker - a.elbow).normalized();
  a.wrist = a.elbow + kForearm * stature * along;
  a.hand = a.wrist + 0.45 * kHandLength * stature * along;
  a.tip = a.wrist + kHandLength * stature * along;
  const Vector3d across = along.cross(Vector3d::UnitZ()).normalized() * side;  // towards the thumb side
  a.thumb = a.wrist + 0.5 * kHandLength * stature * along - 0.25 * kHandLength * stature * across;
  a.index = a.wrist + 0.75 * kHandLength * stature * along - 0.12 * kHandLength * stature * across;
  a.pinky = a.wrist + 0.7 * kHandLength * stature * along + 0.15 * kHandLength * stature * across;
  return a;
}

// One side's leg: hip, knee, ankle, heel, the foot's middle and its tip.
struct Leg {
  Vector3d hip, knee, ankle, heel, foot, tip;
};

Leg leg(const BodyKinematics& body, const Participant& p, int f, double t, const RigidPose& pelvis) {
  const Anthropometry& b = p.body;
  const double side = f == 0 ? 1.0 : -1.0;
  Leg l;
  l.hip = pelvis.apply(Vector3d(0, side * kHipLateralOfAsis * b.asis_width, 0));
  Eigen::Vector2d floor;
  double yaw = 0, lift = 0;
  body.foot(f, t, floor, yaw, lift);
  const Vector3d heading(std::cos(yaw), std::sin(yaw), 0);
  l.ankle = Vector3d(floor.x(), floor.y(), lift + kAnkleHeight * b.stature);
  l.heel = l.ankle - 0.045 * b.stature * heading - 0.025 * b.stature * Vector3d::UnitZ();
  l.tip = body.toe(f, t);
  l.foot = l.ankle + 0.6 * (l.tip - l.ankle);
  l.knee = middle_joint(l.hip, l.ankle, kThigh * b.stature, kShank * b.stature, pelvis.rotation.col(0));
  return l;
}

// Every point of both sets by name, at time t.
std::map<std::string, Vector3d> body_points(const BodyKinematics& body, const Participant& p, const TrialPlan& plan,
                                            double t) {
  const Anthropometry& b = p.body;
  const double H = b.stature, flex = body.flexion(t);
  const RigidPose pelvis = body.pelvis(t, flex), trunk = body.trunk(t, flex), head = body.head(t, flex);
  std::map<std::string, Vector3d> at;
  const double shoulder_up = b.shoulder_height - b.lumbar_height;
  at["SpineBase"] = pelvis.origin;
  at["SpineMid"] = trunk.apply(Vector3d(0, 0, 0.5 * shoulder_up));
  at["SpineShoulder"] = trunk.apply(Vector3d(0, 0, shoulder_up));
  at["Neck"] = head.origin;
  at["Head"] = head.apply(Vector3d(0.02 * H, 0, 0.06 * H));
  const auto face = [&](const char* name, double forward, double left, double up) {
    at[name] = head.apply(Vector3d(forward * H, left * H, up * H));
  };
  face("nose", 0.065, 0, 0.05);
  for (const double s : {1.0, -1.0}) {
    const std::string side = s > 0 ? "left" : "right";
    face((side + "_eye_inner").c_str(), 0.055, s * 0.012, 0.066);
    face((side + "_eye").c_str(), 0.052, s * 0.02, 0.066);
    face((side + "_eye_outer").c_str(), 0.047, s * 0.032, 0.066);
    face((side + "_ear").c_str(), 0.0, s * 0.045, 0.055);
    face(("mouth_" + side).c_str(), 0.055, s * 0.015, 0.025);
  }
  for (const Hand h : {Hand::kLeft, Hand::kRight}) {
    const Arm a = arm(body, H, h, t, trunk);
    const std::string K = h == Hand::kLeft ? "Left" : "Right", m = h == Hand::kLeft ? "left_" : "right_";
    at["Shoulder" + K] = at[m + "shoulder"] = a.shoulder;
    at["Elbow" + K] = at[m + "elbow"] = a.elbow;
    at["Wrist" + K] = at[m + "wrist"] = a.wrist;
    at["Hand" + K] = a.hand;
    at["HandTip" + K] = a.tip;
    at["Thumb" + K] = at[m + "thumb"] = a.thumb;
    at[m + "index"] = a.index;
    at[m + "pinky"] = a.pinky;
  }
  for (int f = 0; f < 2; ++f) {
    const Leg l = leg(body, p, f, t, pelvis);
    const std::string K = f == 0 ? "Left" : "Right", m = f == 0 ? "left_" : "right_";
    at["Hip" + K] = at[m + "hip"] = l.hip;
    at["Knee" + K] = at[m + "knee"] = l.knee;
    at["Ankle" + K] = at[m + "ankle"] = l.ankle;
    at["Foot" + K] = l.foot;
    at[m + "heel"] = l.heel;
    at[m + "foot_index"] = l.tip;
  }
  at["BOWL"] = body.bowl(t).apply(Vector3d(0, 0, 0.5 * plan.bowl_height));
  return at;
}

}  // namespace

std::vector<Eigen::Vector3d> tracker_joints(const BodyKinematics& body, const Participant& participant,
                                            const TrialPlan& plan, PointSet set, double t) {
  if (set == PointSet::kMarkers) throw std::invalid_argument("tracker_joints: markers are not a tracker's point set");
  const std::map<std::string, Vector3d> at = body_points(body, participant, plan, t);
  std::vector<Eigen::Vector3d> out;
  for (const std::string& name : point_set_names(set)) out.push_back(at.at(name));
  return out;
}

}  // namespace motion::sim
