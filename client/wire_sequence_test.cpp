#include "client/wire_sequence.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "core/mocap/naming/markers.h"

namespace motion::client {
namespace {

Trial two_frame_trial(std::vector<std::string> names) {
  Trial t;
  t.id = "t1";
  t.frame_rate_hz = 120;
  t.frames = 2;
  t.marker_names = std::move(names);
  const std::size_t n = t.marker_names.size();
  for (std::size_t i = 0; i < 2 * n * 3; ++i) t.positions.push_back(static_cast<double>(i));
  return t;
}

TEST(WireSequence, KeepsCanonicalMarkersStrippedOfTheSubjectPrefix) {
  const Trial t = two_frame_trial({"sub01:LFHD", "EXTRA", "sub01:BOWL"});
  const motion::v1::Sequence s = to_sequence(t);
  ASSERT_EQ(s.marker_names_size(), 2);
  EXPECT_EQ(s.marker_names(0), "LFHD");
  EXPECT_EQ(s.marker_names(1), "BOWL");
  EXPECT_EQ(s.frames(), 2u);
  EXPECT_DOUBLE_EQ(s.frame_rate_hz(), 120);
  // Frame 1, BOWL (column 2 of 3): positions 15, 16, 17 of the trial.
  ASSERT_EQ(s.positions_size(), 2 * 2 * 3);
  EXPECT_FLOAT_EQ(s.positions(9), 15);
  EXPECT_FLOAT_EQ(s.positions(11), 17);
}

TEST(WireSequence, KeepsTheFirstOfDuplicateNames) {
  const Trial t = two_frame_trial({"LFHD", "other:LFHD"});
  const motion::v1::Sequence s = to_sequence(t);
  ASSERT_EQ(s.marker_names_size(), 1);
  EXPECT_FLOAT_EQ(s.positions(0), 0);
  EXPECT_FLOAT_EQ(s.positions(3), 6);  // frame 1 starts at the trial's position 6
}

TEST(WireSequence, RefusesATrialWithoutCanonicalMarkers) {
  EXPECT_THROW(to_sequence(two_frame_trial({"A", "B"})), std::runtime_error);
}

TEST(WireSequence, ATrackersPointSetKeepsItsJointsAndNamesTheSet) {
  const Trial t = two_frame_trial({"P01:SpineBase", "LFHD", "P01:HandLeft", "P01:BOWL"});
  const motion::v1::Sequence s = to_sequence(t, "kinect-v2");
  EXPECT_EQ(s.point_set(), "kinect-v2");
  ASSERT_EQ(s.marker_names_size(), 3);
  EXPECT_EQ(s.marker_names(0), "SpineBase");
  EXPECT_EQ(s.marker_names(1), "HandLeft");
  EXPECT_EQ(s.marker_names(2), "BOWL");
  EXPECT_EQ(to_sequence(t).point_set(), "");  // markers: LFHD and BOWL
  EXPECT_EQ(to_sequence(t).marker_names_size(), 2);
  EXPECT_THROW(to_sequence(two_frame_trial({"LFHD"}), "mediapipe-pose"), std::runtime_error);
  EXPECT_THROW(to_sequence(t, "kinect"), std::invalid_argument);
}

TEST(WireSequence, ATimedTrialsFrameTimesAreSentAsTimestamps) {
  Trial t = two_frame_trial({"P01:SpineBase", "P01:BOWL"});
  EXPECT_EQ(to_sequence(t, "kinect-v2").timestamps_s_size(), 0);
  t.timestamps_s = {0.003, 0.0342};
  const motion::v1::Sequence s = to_sequence(t, "kinect-v2");
  ASSERT_EQ(s.timestamps_s_size(), 2);
  EXPECT_EQ(s.timestamps_s(0), 0.003);
  EXPECT_EQ(s.timestamps_s(1), 0.0342);
}

TEST(WireSequence, RoundTripsAndDefaultsToTheCanonicalNames) {
  const Trial t = two_frame_trial({"LFHD", "C7"});
  const Trial back = to_trial(to_sequence(t));
  EXPECT_EQ(back.id, "t1");
  EXPECT_EQ(back.marker_names, t.marker_names);
  EXPECT_EQ(back.positions, t.positions);
  motion::v1::Sequence bare;
  bare.set_frames(0);
  EXPECT_EQ(to_trial(bare).marker_names.size(), kMarkerNames.size());
}

}  // namespace
}  // namespace motion::client
