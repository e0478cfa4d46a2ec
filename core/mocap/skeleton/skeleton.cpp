#include "core/mocap/skeleton/skeleton.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/mocap/naming/markers.h"
#include "core/mocap/preprocessing/gap_filling.h"

namespace motion {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kBodyMarkers = 15;  // kMarkerNames without BOWL
enum Marker : int {
  kLFHD,
  kRFHD,
  kLBHD,
  kRBHD,
  kC7,
  kLSHO,
  kRSHO,
  kLASI,
  kRASI,
  kLPSI,
  kRPSI,
  kLHND,
  kRHND,
  kLTOE,
  kRTOE,
};
constexpr double kShoulderBelowAcromion = 0.04;  // m, thorax frame
constexpr double kToeAheadOfAnkle = 0.14;        // m, level, in the pelvis heading
constexpr double kAnkleAboveToe = 0.07;          // m
constexpr double kUpperArmShare = 0.47;          // of shoulder-to-hand-marker
constexpr double kThighShare = 0.5;              // of hip-to-ankle
constexpr double kRidge = 1e-4;                  // per sample, pulls a fitted joint to its prior
// Flexion limits of the two-bone joints, from straight: the normal active
// ranges of the American Academy of Orthopaedic Surgeons (elbow 0-150
// degrees, knee 0-135 degrees). Hyperextension cannot happen: the chain
// always bends towards its pole.
constexpr double kElbowMaxFlexion = 150 * M_PI / 180;
constexpr double kKneeMaxFlexion = 135 * M_PI / 180;

struct Pose {
  Vector3d origin = Vector3d::Zero();
  Matrix3d rotation = Matrix3d::Identity();  // columns: the x, y, z axes
  Vector3d apply(const Vector3d& local) const { return origin + rotation * local; }
  Vector3d local(const Vector3d& world) const { return rotation.transpose() * (world - origin); }
};

// x along `forward` made perpendicular to `left`, y along `left`, z = x cross y.
Matrix3d frame_forward_left(const Vector3d& forward, const Vector3d& left) {
  const Vector3d y = left.normalized();
  const Vector3d x = (forward - forward.dot(y) * y).normalized();
  Matrix3d r;
  r << x, y, x.cross(y);
  return r;
}

// y along `left`, z along `up` made perpendicular to it, x = y cross z.
Matrix3d frame_left_up(const Vector3d& left, const Vector3d& up) {
  const Vector3d y = left.normalized();
  const Vector3d z = (up - up.dot(y) * y).normalized();
  Matrix3d r;
  r << y.cross(z), y, z;
  return r;
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

Vector3d median(const std::vector<Vector3d>& v) {
  Vector3d m;
  for (int a = 0; a < 3; ++a) {
    std::vector<double> axis;
    for (const Vector3d& p : v) axis.push_back(p[a]);
    m[a] = median(axis);
  }
  return m;
}

// The point c that keeps each point set at a constant distance from it (least
// squares on |p - c|^2 = r_k^2, one radius per set), with a ridge term
// pulling c towards `prior` where the motion leaves it undetermined.
Vector3d sphere_centre(const std::vector<std::vector<Vector3d>>& sets, const Vector3d& prior) {
  const int k = static_cast<int>(sets.size());
  Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(3 + k, 3 + k);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(3 + k);
  std::size_t samples = 0;
  for (int s = 0; s < k; ++s) {
    for (const Vector3d& p : sets[static_cast<std::size_t>(s)]) {
      Eigen::VectorXd row = Eigen::VectorXd::Zero(3 + k);
      row.head<3>() = 2 * p;
      row[3 + s] = 1;
      normal += row * row.transpose();
      rhs += row * p.squaredNorm();
      ++samples;
    }
  }
  const double lambda = kRidge * static_cast<double>(samples);
  normal.topLeftCorner<3, 3>() += lambda * Matrix3d::Identity();
  rhs.head<3>() += lambda * prior;
  return normal.ldlt().solve(rhs).head<3>();
}

// A bone of length `length` from `from` towards `target`.
Vector3d bone_end(const Vector3d& from, const Vector3d& target, double length) {
  return from + length * (target - from).normalized();
}

struct TwoBoneChain {
  Vector3d middle, end;
};

// A two-bone chain (lengths l1, l2) from `root` towards `target`, bent
// towards `pole` (so it never bends the other way). Within its flexion limit
// the end is at the target; a target closer to the root than the chain at
// `max_flexion` (radians from straight) gets the chain at that flexion, its
// end short of the target on the root-target line; a target out of reach
// gets the straight chain towards it. With a, b the bones and c the
// root-end distance, the interior angle at the middle joint is
// gamma = pi - flexion and c^2 = a^2 + b^2 - 2 a b cos(gamma).
TwoBoneChain two_bone_chain(const Vector3d& root, const Vector3d& target, double l1, double l2, const Vector3d& pole,
                            double max_flexion) {
  const Vector3d d = target - root;
  const Vector3d u = d.norm() > 1e-9 ? Vector3d(d.normalized()) : Vector3d(pole.normalized());
  const double shortest = std::sqrt(std::max(0.0, l1 * l1 + l2 * l2 - 2 * l1 * l2 * std::cos(M_PI - max_flexion)));
  const double dist = std::clamp(d.norm(), std::max(shortest, 1e-9), l1 + l2);
  const double along = (l1 * l1 - l2 * l2 + dist * dist) / (2 * dist);
  const double out = std::sqrt(std::max(0.0, l1 * l1 - along * along));
  Vector3d v = pole - pole.dot(u) * u;
  if (v.norm() < 1e-9) v = u.unitOrthogonal();
  const Vector3d middle = root + along * u + out * v.normalized();
  const Vector3d end_target = root + dist * u;
  return {middle, bone_end(middle, end_target, l2)};
}

struct Fitter {
  Trial filled;
  std::array<int64_t, kBodyMarkers> column{};
  std::vector<int64_t> frames;  // the frames with every body marker
  Skeleton out;

  Vector3d at(int64_t f, int m) const {
    const int64_t c = column[static_cast<std::size_t>(m)];
    return {filled.at(f, c, 0), filled.at(f, c, 1), filled.at(f, c, 2)};
  }
  Vector3d mid(int64_t f, int a, int b) const { return 0.5 * (at(f, a) + at(f, b)); }
  Pose pelvis(int64_t f) const {
    return {mid(f, kLASI, kRASI),
            frame_forward_left(mid(f, kLASI, kRASI) - mid(f, kLPSI, kRPSI), at(f, kLASI) - at(f, kRASI))};
  }
  Pose head(int64_t f) const {
    const Vector3d centre = 0.5 * (mid(f, kLFHD, kRFHD) + mid(f, kLBHD, kRBHD));
    return {centre, frame_forward_left(mid(f, kLFHD, kRFHD) - mid(f, kLBHD, kRBHD),
                                       mid(f, kLFHD, kLBHD) - mid(f, kRFHD, kRBHD))};
  }
  SegmentRotations& segments(std::size_t i) { return out.segments[static_cast<std::size_t>(frames[i])]; }
  Vector3d& joint(std::size_t i, Joint j) {
    return out.joints[static_cast<std::size_t>(frames[i])][static_cast<int>(j)];
  }
  void set_marker(std::size_t i, int m, const Vector3d& p) {
    for (int a = 0; a < 3; ++a) out.markers.at(frames[i], column[static_cast<std::size_t>(m)], a) = p[a];
  }

  void prepare(const Trial& trial);
  void fit_trunk();
  void fit_head();
  void fit_arm(int side);
  void fit_leg(int side);

  std::vector<Pose> thorax;  // per fitted frame, origin at the end of the spine
};

void Fitter::prepare(const Trial& trial) {
  for (int m = 0; m < kBodyMarkers; ++m) {
    const std::string name(kMarkerNames[static_cast<std::size_t>(m)]);
    column[static_cast<std::size_t>(m)] = trial.marker_index(name);
    if (column[static_cast<std::size_t>(m)] < 0) {
      throw std::invalid_argument("fit_skeleton: the trial has no marker " + name +
                                  " (map it onto the canonical markers first)");
    }
  }
  filled = trial;
  GapFillOptions linear;
  linear.method = GapMethod::kLinear;
  fill_gaps(filled, linear);
  for (int64_t f = 0; f < filled.frames; ++f) {
    bool all = true;
    for (int m = 0; m < kBodyMarkers; ++m) all = all && filled.present(f, column[static_cast<std::size_t>(m)]);
    if (all) frames.push_back(f);
  }
  if (frames.empty()) throw std::invalid_argument("fit_skeleton: no frame has all 15 body markers");
  out.frames = trial.frames;
  std::array<Vector3d, kJointCount> none;
  none.fill(Vector3d::Constant(kNaN));
  out.joints.assign(static_cast<std::size_t>(trial.frames), none);
  const Matrix3d unknown = Matrix3d::Constant(kNaN);
  out.segments.assign(static_cast<std::size_t>(trial.frames), SegmentRotations{unknown, unknown, unknown});
  out.markers = filled;
}

// Pelvis, hips (Harrington), the lumbar joint, the spine and the thorax with
// C7 and the shoulder markers.
void Fitter::fit_trunk() {
  std::vector<double> widths, depths;
  for (const int64_t f : frames) {
    widths.push_back((at(f, kLASI) - at(f, kRASI)).norm());
    depths.push_back((mid(f, kLASI, kRASI) - mid(f, kLPSI, kRPSI)).norm());
  }
  SkeletonLengths& len = out.lengths;
  len.pelvis_width = median(widths);
  len.pelvis_depth = median(depths);
  const double x = -0.24 * len.pelvis_depth - 0.0099, y = 0.33 * len.pelvis_width + 0.0073;
  const double z = -0.30 * len.pelvis_width - 0.0109;
  std::vector<std::vector<Vector3d>> trunk(3);
  for (const int64_t f : frames) {
    const Pose p = pelvis(f);
    for (int k = 0; k < 3; ++k) trunk[static_cast<std::size_t>(k)].push_back(p.local(at(f, kC7 + k)));
  }
  const Vector3d lumbar_local = sphere_centre(trunk, Vector3d(-0.5 * len.pelvis_depth, 0, 0.08));
  std::vector<double> spine;
  for (const int64_t f : frames) spine.push_back((mid(f, kLSHO, kRSHO) - pelvis(f).apply(lumbar_local)).norm());
  len.spine = median(spine);
  std::array<std::vector<Vector3d>, 3> offsets;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const int64_t f = frames[i];
    const Pose p = pelvis(f);
    const Vector3d lumbar = p.apply(lumbar_local);
    const Vector3d top = mid(f, kLSHO, kRSHO);
    const Pose t{bone_end(lumbar, top, len.spine), frame_left_up(at(f, kLSHO) - at(f, kRSHO), top - lumbar)};
    thorax.push_back(t);
    for (int k = 0; k < 3; ++k) offsets[static_cast<std::size_t>(k)].push_back(t.local(at(f, kC7 + k)));
    joint(i, Joint::kPelvis) = p.origin;
    segments(i).pelvis = p.rotation;
    segments(i).thorax = t.rotation;
    joint(i, Joint::kLeftHip) = p.apply(Vector3d(x, y, z));
    joint(i, Joint::kRightHip) = p.apply(Vector3d(x, -y, z));
    joint(i, Joint::kLumbar) = lumbar;
    joint(i, Joint::kThorax) = t.origin;
  }
  for (int k = 0; k < 3; ++k) {
    const Vector3d local = median(offsets[static_cast<std::size_t>(k)]);
    for (std::size_t i = 0; i < frames.size(); ++i) set_marker(i, kC7 + k, thorax[i].apply(local));
  }
}

// The neck joint (fitted in the thorax frame), the neck and the head markers.
void Fitter::fit_head() {
  std::vector<std::vector<Vector3d>> head_markers(4);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    for (int k = 0; k < 4; ++k) head_markers[static_cast<std::size_t>(k)].push_back(thorax[i].local(at(frames[i], k)));
  }
  const Vector3d neck_local = sphere_centre(head_markers, Vector3d(0, 0, 0.08));
  std::vector<double> necks;
  for (std::size_t i = 0; i < frames.size(); ++i)
    necks.push_back((head(frames[i]).origin - thorax[i].apply(neck_local)).norm());
  out.lengths.neck = median(necks);
  std::array<std::vector<Vector3d>, 4> offsets;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const Pose h = head(frames[i]);
    for (int k = 0; k < 4; ++k) offsets[static_cast<std::size_t>(k)].push_back(h.local(at(frames[i], k)));
  }
  std::array<Vector3d, 4> local;
  for (int k = 0; k < 4; ++k) local[static_cast<std::size_t>(k)] = median(offsets[static_cast<std::size_t>(k)]);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const Vector3d neck = thorax[i].apply(neck_local);
    const Pose measured = head(frames[i]);
    const Pose h{bone_end(neck, measured.origin, out.lengths.neck), measured.rotation};
    joint(i, Joint::kNeck) = neck;
    joint(i, Joint::kHead) = h.origin;
    segments(i).head = h.rotation;
    for (int k = 0; k < 4; ++k) set_marker(i, k, h.apply(local[static_cast<std::size_t>(k)]));
  }
}

// side 0 left, 1 right: shoulder joint, elbow (two-bone IK, bent back and
// out) and the hand marker.
void Fitter::fit_arm(int side) {
  const int acromion = side == 0 ? kLSHO : kRSHO, hand = side == 0 ? kLHND : kRHND;
  const double out_sign = side == 0 ? 1.0 : -1.0;
  std::vector<Vector3d> shoulder_local;
  for (std::size_t i = 0; i < frames.size(); ++i) shoulder_local.push_back(thorax[i].local(at(frames[i], acromion)));
  const Vector3d joint_local = median(shoulder_local) - Vector3d(0, 0, kShoulderBelowAcromion);
  double reach = 0;
  for (std::size_t i = 0; i < frames.size(); ++i)
    reach = std::max(reach, (at(frames[i], hand) - thorax[i].apply(joint_local)).norm());
  const auto s = static_cast<std::size_t>(side);
  out.lengths.upper_arm[s] = kUpperArmShare * reach;
  out.lengths.forearm[s] = reach - out.lengths.upper_arm[s];
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const Vector3d shoulder = thorax[i].apply(joint_local);
    const Vector3d target = at(frames[i], hand);
    const Vector3d pole = thorax[i].rotation * Vector3d(-1, 0.5 * out_sign, -0.5);
    const TwoBoneChain arm =
        two_bone_chain(shoulder, target, out.lengths.upper_arm[s], out.lengths.forearm[s], pole, kElbowMaxFlexion);
    const Vector3d& elbow = arm.middle;
    const Vector3d& end = arm.end;
    joint(i, side == 0 ? Joint::kLeftShoulder : Joint::kRightShoulder) = shoulder;
    joint(i, side == 0 ? Joint::kLeftElbow : Joint::kRightElbow) = elbow;
    joint(i, side == 0 ? Joint::kLeftHand : Joint::kRightHand) = end;
    set_marker(i, hand, end);
  }
}

// side 0 left, 1 right: knee (two-bone IK from the hip joint centre, bent
// forward), ankle and toe.
void Fitter::fit_leg(int side) {
  const int toe = side == 0 ? kLTOE : kRTOE;
  const Joint hip = side == 0 ? Joint::kLeftHip : Joint::kRightHip;
  const auto s = static_cast<std::size_t>(side);
  std::vector<Vector3d> foot(frames.size());  // from the ankle to the toe marker
  double reach = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    Vector3d heading = pelvis(frames[i]).rotation.col(0);
    heading.z() = 0;
    foot[i] = kToeAheadOfAnkle * heading.normalized() - Vector3d(0, 0, kAnkleAboveToe);
    reach = std::max(reach, (at(frames[i], toe) - foot[i] - joint(i, hip)).norm());
  }
  out.lengths.thigh[s] = kThighShare * reach;
  out.lengths.shank[s] = reach - out.lengths.thigh[s];
  out.lengths.foot[s] = foot.front().norm();
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const Vector3d target = at(frames[i], toe) - foot[i];
    const Vector3d pole = pelvis(frames[i]).rotation.col(0);
    const TwoBoneChain leg =
        two_bone_chain(joint(i, hip), target, out.lengths.thigh[s], out.lengths.shank[s], pole, kKneeMaxFlexion);
    const Vector3d& knee = leg.middle;
    const Vector3d& ankle = leg.end;
    joint(i, side == 0 ? Joint::kLeftKnee : Joint::kRightKnee) = knee;
    joint(i, side == 0 ? Joint::kLeftAnkle : Joint::kRightAnkle) = ankle;
    joint(i, side == 0 ? Joint::kLeftToe : Joint::kRightToe) = ankle + foot[i];
    set_marker(i, toe, ankle + foot[i]);
  }
}

}  // namespace

Skeleton fit_skeleton(const Trial& trial) {
  Fitter fitter;
  fitter.prepare(trial);
  fitter.fit_trunk();
  fitter.fit_head();
  for (int side = 0; side < 2; ++side) {
    fitter.fit_arm(side);
    fitter.fit_leg(side);
  }
  // Frames without every body marker: no skeleton, no skeleton markers.
  std::vector<bool> fitted(static_cast<std::size_t>(trial.frames), false);
  for (const int64_t f : fitter.frames) fitted[static_cast<std::size_t>(f)] = true;
  for (int64_t f = 0; f < trial.frames; ++f) {
    if (fitted[static_cast<std::size_t>(f)]) continue;
    for (int m = 0; m < kBodyMarkers; ++m)
      for (int a = 0; a < 3; ++a) fitter.out.markers.at(f, fitter.column[static_cast<std::size_t>(m)], a) = kNaN;
  }
  return std::move(fitter.out);
}

double marker_rms(const Skeleton& skeleton, const Trial& trial, const std::string& marker) {
  const int64_t a = skeleton.markers.marker_index(marker), b = trial.marker_index(marker);
  if (a < 0 || b < 0) throw std::invalid_argument("marker_rms: no marker " + marker);
  double sum = 0;
  int64_t n = 0;
  for (int64_t f = 0; f < std::min(trial.frames, skeleton.markers.frames); ++f) {
    if (!skeleton.markers.present(f, a) || !trial.present(f, b)) continue;
    for (int k = 0; k < 3; ++k) sum += std::pow(skeleton.markers.at(f, a, k) - trial.at(f, b, k), 2);
    ++n;
  }
  return n == 0 ? kNaN : std::sqrt(sum / static_cast<double>(n));
}

const char* joint_name(Joint j) {
  static const char* const names[kJointCount] = {
      "pelvis",        "left_hip",       "right_hip",   "lumbar",      "thorax",    "neck",       "head",
      "left_shoulder", "right_shoulder", "left_elbow",  "right_elbow", "left_hand", "right_hand", "left_knee",
      "right_knee",    "left_ankle",     "right_ankle", "left_toe",    "right_toe"};
  return names[static_cast<int>(j)];
}

}  // namespace motion
