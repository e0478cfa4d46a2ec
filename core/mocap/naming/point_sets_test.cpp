// Tracker point sets: the names in their trackers' orders, the virtual markers
// of joints placed where a body's markers would be (within a few centimetres
// on a synthetic carry whose joints are derived from its markers), and every
// malformed set refused naming the point.
#include "core/mocap/naming/point_sets.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/mocap/dataset/synthetic_carry.h"
#include "core/mocap/naming/markers.h"
#include "tests/support/tracker_fixtures.h"

namespace motion {
namespace {

using ::testing::HasSubstr;

using testing_support::kinect_joints_from_markers;

TEST(PointSetsTest, NamesFollowTheTrackers) {
  const auto& kinect = point_set_names(PointSet::kKinectV2);
  ASSERT_EQ(kinect.size(), 26u);
  EXPECT_EQ(kinect.front(), "SpineBase");
  EXPECT_EQ(kinect[20], "SpineShoulder");
  EXPECT_EQ(kinect[24], "ThumbRight");
  EXPECT_EQ(kinect.back(), "BOWL");
  const auto& mediapipe = point_set_names(PointSet::kMediaPipePose);
  ASSERT_EQ(mediapipe.size(), 34u);
  EXPECT_EQ(mediapipe.front(), "nose");
  EXPECT_EQ(mediapipe[11], "left_shoulder");
  EXPECT_EQ(mediapipe[32], "right_foot_index");
  EXPECT_EQ(parse_point_set(""), PointSet::kMarkers);
  EXPECT_EQ(parse_point_set("kinect-v2"), PointSet::kKinectV2);
  EXPECT_EQ(to_string(PointSet::kMediaPipePose), "mediapipe-pose");
  EXPECT_THROW(parse_point_set("openpose"), std::invalid_argument);
}

TEST(PointSetsTest, VirtualMarkersSitWhereTheBodysMarkersAre) {
  const Trial markers = make_synthetic_carry();
  const Trial canonical = canonical_from_joints(kinect_joints_from_markers(markers), PointSet::kKinectV2);
  ASSERT_EQ(canonical.frames, markers.frames);
  ASSERT_EQ(canonical.marker_names, std::vector<std::string>(kMarkerNames.begin(), kMarkerNames.end()));
  for (int m = 0; m < kMarkerCount; ++m) {
    double worst = 0;
    for (int64_t f = 0; f < markers.frames; f += 7) {
      double d2 = 0;
      for (int a = 0; a < 3; ++a) d2 += std::pow(canonical.at(f, m, a) - markers.at(f, m, a), 2);
      worst = std::max(worst, std::sqrt(d2));
    }
    EXPECT_LT(worst, 0.12) << kMarkerNames[static_cast<std::size_t>(m)];  // placement differs by centimetres
  }
}

TEST(PointSetsTest, MalformedSetsAreRefusedNamingThePoint) {
  Trial t = kinect_joints_from_markers(make_synthetic_carry());
  Trial unknown = t;
  unknown.marker_names[5] = "Shoulder";
  EXPECT_THAT([&] { canonical_from_joints(unknown, PointSet::kKinectV2); },
              testing::ThrowsMessage<std::invalid_argument>(HasSubstr("'Shoulder' is not a point of kinect-v2")));
  Trial twice = t;
  twice.marker_names[5] = "ShoulderLeft";
  EXPECT_THAT([&] { canonical_from_joints(twice, PointSet::kKinectV2); },
              testing::ThrowsMessage<std::invalid_argument>(HasSubstr("'ShoulderLeft' is listed twice")));
  Trial no_bowl = t;
  no_bowl.marker_names.back() = "Bowl";
  EXPECT_THAT([&] { canonical_from_joints(no_bowl, PointSet::kKinectV2); },
              testing::ThrowsMessage<std::invalid_argument>(HasSubstr("'Bowl' is not a point of kinect-v2")));
  Trial without_bowl = Trial::empty({t.marker_names.begin(), t.marker_names.end() - 1}, t.frames, t.frame_rate_hz);
  EXPECT_THAT([&] { canonical_from_joints(without_bowl, PointSet::kKinectV2); },
              testing::ThrowsMessage<std::invalid_argument>(HasSubstr("needs 'BOWL'")));
  // Aliases rename a client's names onto the set's.
  Trial renamed = t;
  renamed.marker_names.back() = "object";
  EXPECT_NO_THROW(canonical_from_joints(renamed, PointSet::kKinectV2, {{"object", "BOWL"}}));
  // A frame without a body frame (a shoulder lost) has gaps where the frame is needed, not wrong markers.
  Trial lost = t;
  for (int a = 0; a < 3; ++a) lost.at(5, 4, a) = NAN;  // ShoulderLeft
  const Trial c = canonical_from_joints(lost, PointSet::kKinectV2);
  EXPECT_TRUE(std::isnan(c.at(5, 0, 0)));   // LFHD
  EXPECT_FALSE(std::isnan(c.at(5, 6, 0)));  // RSHO: the joint itself
  EXPECT_FALSE(std::isnan(c.at(6, 0, 0)));
}

}  // namespace
}  // namespace motion
