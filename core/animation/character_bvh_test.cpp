// The character BVH: 23 joints with End Sites after the leaves, 6 channels
// on root, hips and bowl, one MOTION line per frame whose angles give back
// the animation's rotations.
#include "core/animation/character_bvh.h"

#include <gtest/gtest.h>

#include <numbers>
#include <sstream>

#include "core/animation/zxy_euler.h"
#include "tests/support/simulated_trials.h"

namespace motion {
namespace {

using Eigen::AngleAxisd;
using Eigen::Quaterniond;
using Eigen::Vector3d;

int count_of(const std::string& text, const std::string& word) {
  int n = 0;
  for (std::size_t at = text.find(word); at != std::string::npos; at = text.find(word, at + 1)) ++n;
  return n;
}

TEST(CharacterBvhTest, WritesTheRigAndOneLinePerFrameThatGivesBackTheRotations) {
  const CharacterAnimation a = animate_character(test::simulated_study_trial(), {30, RootMotion::kWorld, 1.75});
  const std::string bvh = write_character_bvh(a);
  EXPECT_EQ(bvh.rfind("HIERARCHY\nROOT root\n", 0), 0u);
  EXPECT_EQ(count_of(bvh, "JOINT "), kHumanoidBoneCount - 1);
  EXPECT_EQ(count_of(bvh, "End Site"), 6);  // head, hands, toes, bowl
  EXPECT_EQ(count_of(bvh, "CHANNELS 6"), 3);
  EXPECT_NE(bvh.find("JOINT leftHand\n"), std::string::npos);
  std::istringstream in(bvh.substr(bvh.find("MOTION\n")));
  std::string line;
  std::getline(in, line);
  std::getline(in, line);
  EXPECT_EQ(line, "Frames: " + std::to_string(a.frames));
  std::getline(in, line);
  EXPECT_EQ(line, "Frame Time: 0.0333333333");
  int64_t frames = 0;
  const std::size_t hips = bone_index(HumanoidBone::kHips), elbow = bone_index(HumanoidBone::kLeftLowerArm);
  while (std::getline(in, line)) {
    std::istringstream numbers(line);
    std::vector<double> v;
    for (double x; numbers >> x;) v.push_back(x);
    ASSERT_EQ(v.size(), 3u * kHumanoidBoneCount + 9u);
    const CharacterPose& pose = a.poses[static_cast<std::size_t>(frames)];
    EXPECT_NEAR(v[0], pose.translation[0].x(), 1e-6);
    EXPECT_NEAR(v[6], pose.translation[hips].x(), 1e-6);  // root: 6 numbers, then hips' translation
    // The left forearm's angles (bones in file order: root, hips, spine, chest, neck, head, leftShoulder,
    // leftUpperArm, leftLowerArm), each bone 3 numbers, root and hips 6.
    const std::size_t at = 6 + 6 + 3 * (elbow - 2);
    constexpr double deg = std::numbers::pi / 180;
    const Quaterniond q = AngleAxisd(v[at] * deg, Vector3d::UnitZ()) * AngleAxisd(v[at + 1] * deg, Vector3d::UnitX()) *
                          AngleAxisd(v[at + 2] * deg, Vector3d::UnitY());
    EXPECT_LT(q.angularDistance(pose.rotation[elbow]), 1e-6);
    ++frames;
  }
  EXPECT_EQ(frames, a.frames);
}

TEST(ZxyEulerTest, AnglesGiveBackTheRotationAndStayContinuous) {
  const Quaterniond q =
      AngleAxisd(0.3, Vector3d::UnitZ()) * AngleAxisd(-0.7, Vector3d::UnitX()) * AngleAxisd(2.0, Vector3d::UnitY());
  const Vector3d e = zxy_euler_degrees(q) * std::numbers::pi / 180;
  EXPECT_NEAR(e[0], 0.3, 1e-12);
  EXPECT_NEAR(e[1], -0.7, 1e-12);
  EXPECT_NEAR(e[2], 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(continued_angle_degrees(-179, 179), 181);
  EXPECT_DOUBLE_EQ(continued_angle_degrees(10, 5), 10);
}

}  // namespace
}  // namespace motion
