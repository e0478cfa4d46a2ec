#include "core/export/animation_rig.h"

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <stdexcept>

namespace motion {
namespace {

using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

enum class Rotation { kPelvisFrame, kThoraxFrame, kHeadFrame, kBone, kEnd };
// Where a bone's rotation starts before it is turned onto the solver's bone.
enum class Reference { kParent, kThoraxFrame, kHeadFrame };

struct JointSpec {
  const char* name;
  int parent;
  std::optional<Joint> joint;
  Rotation rotation;
  Vector3d rest_direction;  // of the bone to the joint's child (kBone only)
  Reference reference = Reference::kParent;
};

constexpr double kHeadTopAboveHead = 0.10;  // m, the head's end site in the rest pose

const std::vector<JointSpec>& joint_specs() {
  const Vector3d up = Vector3d::UnitY(), left = Vector3d::UnitX(), foot = Vector3d(0, -0.5, 1).normalized();
  static const std::vector<JointSpec> specs = {
      {"pelvis", -1, Joint::kPelvis, Rotation::kPelvisFrame, {}},
      {"lumbar", 0, Joint::kLumbar, Rotation::kBone, up, Reference::kThoraxFrame},
      {"thorax", 1, Joint::kThorax, Rotation::kThoraxFrame, {}},
      {"neck", 2, Joint::kNeck, Rotation::kBone, up, Reference::kHeadFrame},
      {"head", 3, Joint::kHead, Rotation::kHeadFrame, {}},
      {"head_top", 4, std::nullopt, Rotation::kEnd, {}},
      {"left_shoulder", 2, Joint::kLeftShoulder, Rotation::kBone, left},
      {"left_elbow", 6, Joint::kLeftElbow, Rotation::kBone, left},
      {"left_hand", 7, Joint::kLeftHand, Rotation::kEnd, {}},
      {"right_shoulder", 2, Joint::kRightShoulder, Rotation::kBone, -left},
      {"right_elbow", 9, Joint::kRightElbow, Rotation::kBone, -left},
      {"right_hand", 10, Joint::kRightHand, Rotation::kEnd, {}},
      {"left_hip", 0, Joint::kLeftHip, Rotation::kBone, -up},
      {"left_knee", 12, Joint::kLeftKnee, Rotation::kBone, -up},
      {"left_ankle", 13, Joint::kLeftAnkle, Rotation::kBone, foot},
      {"left_toe", 14, Joint::kLeftToe, Rotation::kEnd, {}},
      {"right_hip", 0, Joint::kRightHip, Rotation::kBone, -up},
      {"right_knee", 16, Joint::kRightKnee, Rotation::kBone, -up},
      {"right_ankle", 17, Joint::kRightAnkle, Rotation::kBone, foot},
      {"right_toe", 18, Joint::kRightToe, Rotation::kEnd, {}},
  };
  return specs;
}

// The one child of a bone joint.
int child_of(int joint) {
  const auto& specs = joint_specs();
  for (std::size_t c = 0; c < specs.size(); ++c)
    if (specs[c].parent == joint) return static_cast<int>(c);
  throw std::logic_error("animation rig: a bone joint without a child");
}

// Trial (z up) to rig (Y up) coordinates: (x, y, z) -> (x, z, -y).
Matrix3d rig_from_trial_matrix() {
  Matrix3d c;
  c << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  return c;
}

// A segment frame's rest orientation in the rig: its forward axis on +Z, left on +X, up on +Y.
Matrix3d segment_rest_axes() {
  Matrix3d r;
  r << 0, 1, 0, 0, 0, 1, 1, 0, 0;
  return r;
}

// The rig orientation of a segment frame (identity in the rest pose).
Quaterniond segment_orientation(const Matrix3d& segment) {
  return Quaterniond(rig_from_trial_matrix() * segment * segment_rest_axes().transpose()).normalized();
}

bool is_fitted(const Skeleton& s, std::size_t f) {
  return s.joints[f][0].allFinite() && s.segments[f].pelvis.allFinite() && s.segments[f].thorax.allFinite() &&
         s.segments[f].head.allFinite();
}

// For every frame the nearest fitted frame (the earlier on a tie).
std::vector<std::size_t> nearest_fitted_frames(const Skeleton& s) {
  const std::size_t n = s.joints.size();
  std::vector<std::size_t> nearest(n, n);
  std::vector<std::size_t> distance(n, n + 1);
  std::size_t last = n;
  for (std::size_t f = 0; f < n; ++f) {
    if (is_fitted(s, f)) last = f;
    if (last < n) nearest[f] = last, distance[f] = f - last;
  }
  last = n;
  for (std::size_t f = n; f-- > 0;) {
    if (is_fitted(s, f)) last = f;
    if (last < n && last - f < distance[f]) nearest[f] = last, distance[f] = last - f;
  }
  if (n == 0 || nearest[0] == n) throw std::invalid_argument("animation rig: the skeleton has no fitted frame");
  return nearest;
}

struct FramePose {
  const std::array<Vector3d, kJointCount>& joints;
  const SegmentRotations& segments;

  Vector3d position(const JointSpec& spec) const {
    return rig_from_trial(joints[static_cast<std::size_t>(static_cast<int>(*spec.joint))]);
  }
  Quaterniond segment(Rotation r) const {
    const Matrix3d& m = r == Rotation::kPelvisFrame   ? segments.pelvis
                        : r == Rotation::kThoraxFrame ? segments.thorax
                                                      : segments.head;
    return segment_orientation(m);
  }
};

// Global orientations of every rig joint in one frame.
std::vector<Quaterniond> global_orientations(const FramePose& pose) {
  const auto& specs = joint_specs();
  std::vector<Quaterniond> global(specs.size(), Quaterniond::Identity());
  for (std::size_t j = 0; j < specs.size(); ++j) {
    const JointSpec& spec = specs[j];
    if (spec.rotation == Rotation::kEnd) {
      global[j] = global[static_cast<std::size_t>(spec.parent)];
    } else if (spec.rotation != Rotation::kBone) {
      global[j] = pose.segment(spec.rotation);
    } else {
      const Quaterniond reference = spec.reference == Reference::kParent ? global[static_cast<std::size_t>(spec.parent)]
                                    : spec.reference == Reference::kThoraxFrame ? pose.segment(Rotation::kThoraxFrame)
                                                                                : pose.segment(Rotation::kHeadFrame);
      const JointSpec& child = specs[static_cast<std::size_t>(child_of(static_cast<int>(j)))];
      const Vector3d bone = (pose.position(child) - pose.position(spec)).normalized();
      global[j] = (Quaterniond::FromTwoVectors(reference * spec.rest_direction, bone) * reference).normalized();
    }
  }
  return global;
}

// Rest offsets from one fitted frame: constant in the segment frames, the
// bone length along the rest direction for bones.
std::vector<RigJoint> rig_joints(const FramePose& pose) {
  const auto& specs = joint_specs();
  const std::vector<Quaterniond> global = global_orientations(pose);
  std::vector<RigJoint> joints;
  for (std::size_t j = 0; j < specs.size(); ++j) {
    const JointSpec& spec = specs[j];
    RigJoint rj{spec.name, spec.parent, Vector3d::Zero(), spec.rotation == Rotation::kEnd, spec.joint};
    if (spec.parent >= 0) {
      const JointSpec& parent = specs[static_cast<std::size_t>(spec.parent)];
      if (!spec.joint) {
        rj.offset = kHeadTopAboveHead * Vector3d::UnitY();
      } else if (parent.rotation == Rotation::kBone) {
        rj.offset = (pose.position(spec) - pose.position(parent)).norm() * parent.rest_direction;
      } else {
        rj.offset =
            global[static_cast<std::size_t>(spec.parent)].inverse() * (pose.position(spec) - pose.position(parent));
      }
    }
    joints.push_back(rj);
  }
  return joints;
}

}  // namespace

Vector3d rig_from_trial(const Vector3d& p) { return {p.x(), p.z(), -p.y()}; }
Vector3d trial_from_rig(const Vector3d& p) { return {p.x(), -p.z(), p.y()}; }

int AnimationRig::index_of(const std::string& name) const {
  for (std::size_t j = 0; j < joints.size(); ++j)
    if (joints[j].name == name) return static_cast<int>(j);
  return -1;
}

AnimationRig make_animation_rig(const Skeleton& skeleton, double frame_rate_hz) {
  if (!(frame_rate_hz > 0)) throw std::invalid_argument("animation rig: frame_rate_hz must be > 0");
  const std::vector<std::size_t> nearest = nearest_fitted_frames(skeleton);
  const auto pose_of = [&](std::size_t f) { return FramePose{skeleton.joints[f], skeleton.segments[f]}; };
  AnimationRig rig;
  rig.frame_rate_hz = frame_rate_hz;
  rig.frames = static_cast<int64_t>(skeleton.joints.size());
  rig.joints = rig_joints(pose_of(nearest[0]));
  for (std::size_t f = 0; f < nearest.size(); ++f) {
    const FramePose pose = pose_of(nearest[f]);
    const std::vector<Quaterniond> global = global_orientations(pose);
    std::vector<Quaterniond> local(global.size());
    for (std::size_t j = 0; j < global.size(); ++j) {
      const int parent = rig.joints[j].parent;
      local[j] = parent < 0 ? global[j] : (global[static_cast<std::size_t>(parent)].inverse() * global[j]).normalized();
    }
    rig.root_positions.push_back(pose.position(joint_specs()[0]));
    rig.rotations.push_back(std::move(local));
  }
  return rig;
}

std::vector<Vector3d> rig_joint_positions(const AnimationRig& rig, int64_t frame) {
  if (frame < 0 || frame >= rig.frames) throw std::out_of_range("rig_joint_positions: frame out of range");
  const auto& local = rig.rotations[static_cast<std::size_t>(frame)];
  std::vector<Vector3d> position(rig.joints.size());
  std::vector<Quaterniond> global(rig.joints.size());
  for (std::size_t j = 0; j < rig.joints.size(); ++j) {
    const int parent = rig.joints[j].parent;
    if (parent < 0) {
      position[j] = rig.root_positions[static_cast<std::size_t>(frame)];
      global[j] = local[j];
    } else {
      const auto p = static_cast<std::size_t>(parent);
      position[j] = position[p] + global[p] * rig.joints[j].offset;
      global[j] = global[p] * local[j];
    }
  }
  return position;
}

}  // namespace motion
