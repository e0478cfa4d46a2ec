// Character animation of a simulated study trial: the rig's fixed lengths in
// every frame, unit rotations without sign flips, the hands on their markers, planted toes held, the bowl with
// the hands, root motion in place, and bad options refused.
#include "core/animation/character_animation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "tests/support/simulated_trials.h"

namespace motion {
namespace {

using B = HumanoidBone;
using Eigen::Vector3d;

const CharacterAnimation& animation_at_60() {
  static const CharacterAnimation a = animate_character(test::simulated_study_trial(), {60, RootMotion::kWorld, 1.75});
  return a;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

TEST(CharacterAnimationTest, ResamplesOverTheMotionsSpanAtTheRequestedRate) {
  const Trial trial = test::simulated_study_trial();
  const CharacterAnimation& a = animation_at_60();
  const double span = static_cast<double>(trial.frames - 1) / trial.frame_rate_hz;
  EXPECT_EQ(a.frames, static_cast<int64_t>(std::floor(span * 60 + 1e-9)) + 1);
  EXPECT_EQ(a.poses.size(), static_cast<std::size_t>(a.frames));
  EXPECT_EQ(a.contacts.size(), static_cast<std::size_t>(a.frames));
  EXPECT_DOUBLE_EQ(a.frame_rate_hz, 60);
}

TEST(CharacterAnimationTest, EveryBoneKeepsTheRigsLengthInEveryFrame) {
  const CharacterAnimation& a = animation_at_60();
  double worst = 0;
  for (int64_t f = 0; f < a.frames; ++f) {
    const BoneTransforms w = bone_world_transforms(a, f);
    for (std::size_t b = 1; b < w.size(); ++b) {
      if (a.rig.bones[b].translates) continue;
      const auto parent = static_cast<std::size_t>(a.rig.bones[b].parent);
      worst =
          std::max(worst, std::abs((w[b].position - w[parent].position).norm() - a.rig.bones[b].rest_offset.norm()));
    }
  }
  EXPECT_LT(worst, 1e-9);
}

TEST(CharacterAnimationTest, EveryRotationIsUnitAndOnItsPreviousFramesHemisphere) {
  const CharacterAnimation& a = animation_at_60();
  double worst_norm = 0, lowest_dot = 1;
  for (std::size_t f = 0; f < a.poses.size(); ++f) {
    for (std::size_t b = 0; b < a.poses[f].rotation.size(); ++b) {
      worst_norm = std::max(worst_norm, std::abs(a.poses[f].rotation[b].norm() - 1));
      if (f > 0) lowest_dot = std::min(lowest_dot, a.poses[f - 1].rotation[b].dot(a.poses[f].rotation[b]));
    }
  }
  EXPECT_LT(worst_norm, 1e-12);
  EXPECT_GE(lowest_dot, 0);
}

TEST(CharacterAnimationTest, TheHandsFollowTheHandMarkers) {
  const CharacterAnimation& a = animation_at_60();
  std::vector<double> errors;
  for (int64_t f = 0; f < a.frames; ++f) {
    const BoneTransforms w = bone_world_transforms(a, f);
    for (int s = 0; s < 2; ++s)
      errors.push_back((rig_hand_marker(a.rig, w, s) - a.targets[static_cast<std::size_t>(f)].hand[s]).norm());
  }
  EXPECT_LT(median(errors), 0.02);
}

TEST(CharacterAnimationTest, PlantedToesDoNotSlide) {
  const CharacterAnimation& a = animation_at_60();
  double sliding = 0;
  int steps = 0;
  for (int64_t f = 1; f < a.frames; ++f) {
    const BoneTransforms w0 = bone_world_transforms(a, f - 1), w1 = bone_world_transforms(a, f);
    for (int s = 0; s < 2; ++s) {
      if (!a.contacts[f][s] || !a.contacts[f - 1][s]) continue;
      const B toes = s == 0 ? B::kLeftToes : B::kRightToes;
      const Vector3d d = w1[bone_index(toes)].position - w0[bone_index(toes)].position;
      sliding += std::hypot(d.x(), d.z()) * a.frame_rate_hz;
      ++steps;
    }
  }
  ASSERT_GT(steps, 10);
  EXPECT_LT(sliding / steps, 0.01);  // m/s
}

TEST(CharacterAnimationTest, TheBowlStaysWithTheHoldingHands) {
  const CharacterAnimation& a = animation_at_60();
  ASSERT_TRUE(a.has_bowl);
  int held = 0;
  for (int64_t f = 0; f < a.frames; ++f) {
    const BodyTargets& t = a.targets[static_cast<std::size_t>(f)];
    const BoneTransforms w = bone_world_transforms(a, f);
    for (int s = 0; s < 2; ++s) {
      const double marker_distance = (t.hand[s] - t.bowl).norm();
      if (marker_distance > 0.25) continue;
      ++held;
      const double rig_distance = (rig_hand_marker(a.rig, w, s) - w[bone_index(B::kBowl)].position).norm();
      EXPECT_NEAR(rig_distance, marker_distance, 0.03) << "frame " << f << " side " << s;
    }
  }
  EXPECT_GT(held, 0);
}

TEST(CharacterAnimationTest, InPlaceKeepsTheRootAtTheOriginAndTheBodyRelativeToIt) {
  const CharacterAnimation in_place =
      animate_character(test::simulated_study_trial(), {60, RootMotion::kInPlace, 1.75});
  const CharacterAnimation& world = animation_at_60();
  ASSERT_EQ(in_place.frames, world.frames);
  double travelled = 0;
  for (std::size_t f = 0; f < in_place.poses.size(); ++f) {
    const CharacterPose& p = in_place.poses[f];
    EXPECT_EQ(p.translation[bone_index(B::kRoot)], Vector3d::Zero());
    EXPECT_NEAR(p.rotation[bone_index(B::kRoot)].angularDistance(Eigen::Quaterniond::Identity()), 0, 1e-15);
    for (std::size_t b = 1; b < p.rotation.size(); ++b) {
      EXPECT_EQ(p.rotation[b].coeffs(), world.poses[f].rotation[b].coeffs());
      EXPECT_EQ(p.translation[b], world.poses[f].translation[b]);
    }
    travelled = std::max(travelled, (world.poses[f].translation[0] - world.poses[0].translation[0]).norm());
  }
  EXPECT_GT(travelled, 0.03);  // the world root does travel
}

TEST(CharacterAnimationTest, TwoMotionsOfOneHeightShareTheRestPose) {
  const CharacterAnimation a = animate_character(test::simulated_study_trial(0), {30, RootMotion::kWorld, 1.8});
  const CharacterAnimation b = animate_character(test::simulated_study_trial(1), {30, RootMotion::kWorld, 1.8});
  for (std::size_t i = 0; i < a.rig.bones.size(); ++i)
    EXPECT_EQ(a.rig.bones[i].rest_offset, b.rig.bones[i].rest_offset);
}

TEST(CharacterAnimationTest, RefusesBadOptions) {
  const Trial trial = test::simulated_study_trial();
  EXPECT_THROW(animate_character(trial, {0, RootMotion::kWorld, 1.75}), std::invalid_argument);
  EXPECT_THROW(animate_character(trial, {std::numeric_limits<double>::quiet_NaN(), RootMotion::kWorld, 1.75}),
               std::invalid_argument);
  EXPECT_THROW(animate_character(trial, {30, RootMotion::kWorld, 1.2}), std::invalid_argument);
  Trial no_hands = trial;
  no_hands.marker_names[static_cast<std::size_t>(no_hands.marker_index("LHND"))] = "XXXX";
  EXPECT_THROW(animate_character(no_hands, {30, RootMotion::kWorld, 1.75}), std::invalid_argument);
}

}  // namespace
}  // namespace motion
