// The BVH writer: the file parses back (a small reader here), its hierarchy
// is the rig's, Frame Time is 1 / rate, and forward kinematics of the parsed
// offsets and Euler angles puts every solver joint within 1 mm.
#include "core/export/bvh_writer.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "core/export/export_test_support.h"

namespace motion {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

struct ParsedJoint {
  std::string name;  // End Sites: "<parent> end"
  int parent = -1;
  Vector3d offset = Vector3d::Zero();
  std::vector<std::string> channels;
};

struct ParsedBvh {
  std::vector<ParsedJoint> joints;
  int64_t frames = 0;
  double frame_time = 0;
  std::vector<std::vector<double>> values;  // [frame][channel]
};

std::string next(std::istringstream& in) {
  std::string token;
  in >> token;
  return token;
}

void parse_joint(std::istringstream& in, const std::string& name, int parent, ParsedBvh& bvh) {
  const int index = static_cast<int>(bvh.joints.size());
  bvh.joints.push_back({name, parent, Vector3d::Zero(), {}});
  EXPECT_EQ(next(in), "{");
  for (std::string token = next(in); token != "}" && !token.empty(); token = next(in)) {
    if (token == "OFFSET") {
      for (int a = 0; a < 3; ++a) in >> bvh.joints[static_cast<std::size_t>(index)].offset[a];
    } else if (token == "CHANNELS") {
      int n = 0;
      in >> n;
      for (int c = 0; c < n; ++c) bvh.joints[static_cast<std::size_t>(index)].channels.push_back(next(in));
    } else if (token == "JOINT") {
      parse_joint(in, next(in), index, bvh);
    } else if (token == "End") {
      EXPECT_EQ(next(in), "Site");
      parse_joint(in, name + " end", index, bvh);
    } else {
      ADD_FAILURE() << "unexpected token " << token;
      return;
    }
  }
}

ParsedBvh parse_bvh(const std::string& text) {
  std::istringstream in(text);
  ParsedBvh bvh;
  EXPECT_EQ(next(in), "HIERARCHY");
  EXPECT_EQ(next(in), "ROOT");
  parse_joint(in, next(in), -1, bvh);
  EXPECT_EQ(next(in), "MOTION");
  EXPECT_EQ(next(in), "Frames:");
  in >> bvh.frames;
  EXPECT_EQ(next(in), "Frame");
  EXPECT_EQ(next(in), "Time:");
  in >> bvh.frame_time;
  std::size_t channels = 0;
  for (const ParsedJoint& j : bvh.joints) channels += j.channels.size();
  for (int64_t f = 0; f < bvh.frames; ++f) {
    std::vector<double> row(channels);
    for (double& v : row) in >> v;
    bvh.values.push_back(row);
  }
  EXPECT_FALSE(in.fail());
  EXPECT_TRUE(next(in).empty()) << "trailing data";
  return bvh;
}

Matrix3d axis_rotation(char axis, double degrees) {
  const Vector3d unit = axis == 'X' ? Vector3d::UnitX() : axis == 'Y' ? Vector3d::UnitY() : Vector3d::UnitZ();
  return Eigen::AngleAxisd(degrees * std::numbers::pi / 180, unit).toRotationMatrix();
}

// Every joint's (and End Site's) position in frame f, by the BVH convention:
// channel rotations composed in their order, offsets in the parent's frame.
std::map<std::string, Vector3d> forward_kinematics(const ParsedBvh& bvh, int64_t f) {
  std::vector<Vector3d> position(bvh.joints.size());
  std::vector<Matrix3d> global(bvh.joints.size());
  std::size_t v = 0;
  std::map<std::string, Vector3d> out;
  for (std::size_t j = 0; j < bvh.joints.size(); ++j) {
    const ParsedJoint& joint = bvh.joints[j];
    Matrix3d local = Matrix3d::Identity();
    Vector3d translation = joint.offset;
    for (const std::string& c : joint.channels) {
      const double value = bvh.values[static_cast<std::size_t>(f)][v++];
      if (c.find("position") != std::string::npos) translation[c[0] - 'X'] += value;
      if (c.find("rotation") != std::string::npos) local = local * axis_rotation(c[0], value);
    }
    const int p = joint.parent;
    position[j] =
        p < 0 ? translation
              : Vector3d(position[static_cast<std::size_t>(p)] + global[static_cast<std::size_t>(p)] * translation);
    global[j] = p < 0 ? local : Matrix3d(global[static_cast<std::size_t>(p)] * local);
    out[joint.name] = position[j];
  }
  return out;
}

// The BVH name of a solver joint: its own, or the End Site of its parent.
std::string bvh_name(Joint j) {
  switch (j) {
    case Joint::kLeftHand:
      return "left_elbow end";
    case Joint::kRightHand:
      return "right_elbow end";
    case Joint::kLeftToe:
      return "left_ankle end";
    case Joint::kRightToe:
      return "right_ankle end";
    default:
      return joint_name(j);
  }
}

TEST(BvhWriterTest, ParsedBackItsForwardKinematicsPutsEverySolverJointWithin1mm) {
  const Trial trial = test::simulated_study_trial();
  const Skeleton skeleton = fit_skeleton(trial);
  const ParsedBvh bvh = parse_bvh(write_bvh(make_animation_rig(skeleton, trial.frame_rate_hz)));
  ASSERT_EQ(bvh.frames, trial.frames);
  EXPECT_NEAR(bvh.frame_time, 1 / trial.frame_rate_hz, 1e-9);
  ASSERT_EQ(bvh.joints.size(), 20u);
  EXPECT_EQ(bvh.joints[0].name, "pelvis");
  EXPECT_EQ(bvh.joints[0].channels.size(), 6u);
  double worst = 0;
  for (int64_t f = 0; f < bvh.frames; ++f) {
    const std::map<std::string, Vector3d> positions = forward_kinematics(bvh, f);
    for (int j = 0; j < kJointCount; ++j) {
      const auto joint = static_cast<Joint>(j);
      ASSERT_TRUE(positions.count(bvh_name(joint))) << bvh_name(joint);
      const Vector3d got = trial_from_rig(positions.at(bvh_name(joint)));
      worst = std::max(worst, (got - test::skeleton_joint(skeleton, f, joint)).norm());
    }
  }
  EXPECT_LT(worst, 0.001);
  std::printf("BVH forward kinematics: worst joint error %.3g mm over %lld frames\n", worst * 1000,
              static_cast<long long>(bvh.frames));
}

TEST(BvhWriterTest, HierarchyNamesTheParentsAndEndSites) {
  const ParsedBvh bvh = parse_bvh(write_bvh(make_animation_rig(fit_skeleton(test::simulated_study_trial()), 120)));
  std::map<std::string, std::string> parent;
  for (const ParsedJoint& j : bvh.joints)
    if (j.parent >= 0) parent[j.name] = bvh.joints[static_cast<std::size_t>(j.parent)].name;
  EXPECT_EQ(parent["lumbar"], "pelvis");
  EXPECT_EQ(parent["thorax"], "lumbar");
  EXPECT_EQ(parent["neck"], "thorax");
  EXPECT_EQ(parent["head"], "neck");
  EXPECT_EQ(parent["left_shoulder"], "thorax");
  EXPECT_EQ(parent["right_elbow"], "right_shoulder");
  EXPECT_EQ(parent["left_hip"], "pelvis");
  EXPECT_EQ(parent["right_knee"], "right_hip");
  EXPECT_EQ(parent["left_ankle"], "left_knee");
  EXPECT_EQ(parent["head end"], "head");
  EXPECT_EQ(bvh.joints[1].channels, (std::vector<std::string>{"Zrotation", "Xrotation", "Yrotation"}));
}

TEST(BvhWriterTest, ZxyEulerAnglesComposeBackToTheRotation) {
  for (const Vector3d& angles : {Vector3d(10, 20, 30), Vector3d(-170, 80, 135), Vector3d(0, -45, -90)}) {
    const Matrix3d r = axis_rotation('Z', angles[0]) * axis_rotation('X', angles[1]) * axis_rotation('Y', angles[2]);
    EXPECT_TRUE(zxy_euler_degrees(Eigen::Quaterniond(r)).isApprox(angles, 1e-9)) << angles.transpose();
  }
  const Matrix3d locked = axis_rotation('Z', 30) * axis_rotation('X', 90) * axis_rotation('Y', 0);
  const Vector3d a = zxy_euler_degrees(Eigen::Quaterniond(locked));
  const Matrix3d back = axis_rotation('Z', a[0]) * axis_rotation('X', a[1]) * axis_rotation('Y', a[2]);
  EXPECT_TRUE(back.isApprox(locked, 1e-9));
}

}  // namespace
}  // namespace motion
