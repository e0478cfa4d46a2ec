// Rotations between keys by slerp, along the shorter arc.
#include "core/animation/rotation_track.h"

#include <gtest/gtest.h>

#include <numbers>
#include <stdexcept>

namespace motion {
namespace {

using Eigen::AngleAxisd;
using Eigen::Quaterniond;
using Eigen::Vector3d;

TEST(RotationTrackTest, InterpolatesTheAngleUniformlyAboutOneAxis) {
  const double pi = std::numbers::pi;
  const RotationTrack track({Quaterniond::Identity(), Quaterniond(AngleAxisd(pi / 2, Vector3d::UnitY()))}, 0.5);
  for (const double u : {0.0, 0.25, 0.5, 1.0}) {
    const Quaterniond expected(AngleAxisd(u * pi / 2, Vector3d::UnitY()));
    EXPECT_NEAR(track(u * 0.5).angularDistance(expected), 0, 1e-12) << u;
  }
  EXPECT_NEAR(track(5.0).angularDistance(Quaterniond(AngleAxisd(pi / 2, Vector3d::UnitY()))), 0, 1e-12);
}

TEST(RotationTrackTest, TakesTheShorterArcWhenAKeyHasTheOtherSign) {
  const Quaterniond a(AngleAxisd(0.2, Vector3d::UnitX()));
  Quaterniond b(AngleAxisd(0.4, Vector3d::UnitX()));
  b.coeffs() = -b.coeffs();  // the same rotation
  const RotationTrack track({a, b}, 1.0);
  EXPECT_NEAR(track(0.5).angularDistance(Quaterniond(AngleAxisd(0.3, Vector3d::UnitX()))), 0, 1e-12);
}

TEST(RotationTrackTest, RefusesBadInput) {
  EXPECT_THROW(RotationTrack({}, 1), std::invalid_argument);
  EXPECT_THROW(RotationTrack({Quaterniond::Identity()}, -1), std::invalid_argument);
}

}  // namespace
}  // namespace motion
