// A skeleton fitted per motion to the canonical 16 markers (markers.h): the
// joints of pelvis and hips, spine, neck, head, shoulders, upper arms,
// forearms, hands, thighs, shanks and feet in every frame, with segment
// lengths constant over the motion.
//
// How each part is found:
//   - pelvis: a frame from the quadrilateral LASI RASI LPSI RPSI (origin the
//     mid-ASIS, x forward from the mid-PSIS, y to the left, z up); the hip
//     joint centres by Harrington et al. (2007, J Biomech 40:595) from the
//     pelvis width PW and depth PD (medians over the motion):
//     x = -0.24 PD - 9.9 mm, y = +-(0.33 PW + 7.3 mm), z = -0.30 PW - 10.9 mm.
//   - spine: from the lumbar joint, a point of the pelvis frame fitted so that
//     C7 and the shoulder markers keep their distances to it (a functional
//     joint centre: least squares on spheres, pulled towards 10 cm above the
//     mid-ASIS by a small ridge term), to the thorax origin (mid-shoulders).
//     Thorax frame: y from RSHO to LSHO, z up along the spine.
//   - neck: from the neck joint, a thorax point fitted in the same way to the
//     four head markers, to the head centre (their centroid); the head frame
//     from the head quadrilateral (x from the back markers to the front ones,
//     y from the right to the left ones).
//   - shoulders: the joint centre a fixed 4 cm below the acromion marker in
//     the thorax frame.
//   - arms and legs: two-bone inverse kinematics from the shoulder joint to
//     the hand marker (upper arm; forearm and hand as one bone) and from the
//     hip joint centre to the ankle (thigh, shank); the elbow bends towards
//     the back and out, the knee towards the front of the pelvis. The ankle
//     sits a constant foot vector behind and above the toe marker, level, in
//     the pelvis heading. Each limb's length is the longest distance the
//     motion needs (so every target is reached), split 0.47 / 0.53 (arm)
//     and 0.5 / 0.5 (leg) between its bones. Joint limits: the elbow flexes
//     at most 150 degrees and the knee 135 (AAOS normal ranges), and neither
//     hyperextends (the chain bends towards its pole); a target nearer than
//     the limit allows leaves the hand (ankle) short of it.
// Gaps are filled first (gap_filling.h, linear); a frame in which a marker
// is still missing has NaN joints.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/mocap/trial.h"

namespace motion {

enum class Joint : int {
  kPelvis,  // the mid-ASIS, the pelvis frame's origin
  kLeftHip,
  kRightHip,
  kLumbar,  // the spine's root
  kThorax,  // mid-shoulders
  kNeck,
  kHead,  // the head markers' centroid
  kLeftShoulder,
  kRightShoulder,
  kLeftElbow,
  kRightElbow,
  kLeftHand,  // the end of the forearm-and-hand bone: the hand marker
  kRightHand,
  kLeftKnee,
  kRightKnee,
  kLeftAnkle,
  kRightAnkle,
  kLeftToe,
  kRightToe,
};
inline constexpr int kJointCount = 19;
const char* joint_name(Joint j);

// Segment lengths (metres), constant over the motion.
struct SkeletonLengths {
  double pelvis_width = 0, pelvis_depth = 0;  // PW, PD of the Harrington regression
  double spine = 0, neck = 0;
  std::array<double, 2> upper_arm{}, forearm{}, thigh{}, shank{}, foot{};  // [left, right]
};

// The orientations of the three segments with frames of their own in one
// frame of the motion: rotations whose columns are the segment's x (forward),
// y (left) and z (up) axes in trial coordinates.
struct SegmentRotations {
  Eigen::Matrix3d pelvis, thorax, head;
};

struct Skeleton {
  SkeletonLengths lengths;
  int64_t frames = 0;
  // joints[f][j]: joint j (Joint order) in frame f, metres; NaN when frame f lacks a marker.
  std::vector<std::array<Eigen::Vector3d, kJointCount>> joints;
  // segments[f]: the segment frames of frame f (NaN where the joints are).
  // The pelvis frame carries the hips and the lumbar joint, the thorax frame
  // the neck and shoulder joints, as constant offsets.
  std::vector<SegmentRotations> segments;
  // The canonical markers as the skeleton places them (head, C7 and shoulders
  // from their segments' poses, hands and toes at the ends of the limbs);
  // the pelvis markers and BOWL are copied.
  Trial markers;
};

// Throws std::invalid_argument for a trial without the 15 body markers of
// kMarkerNames (map_to_canonical_markers first) or in which one of them is
// never present.
Skeleton fit_skeleton(const Trial& trial);

// Root mean square distance (metres) between the skeleton's and the trial's
// marker, over the frames where both are present; NaN when there are none.
double marker_rms(const Skeleton& skeleton, const Trial& trial, const std::string& marker);

}  // namespace motion
