// Tracker repair: left/right swaps of the whole body or one limb swapped
// back (also when the sequence starts inside one, and across stream chunks),
// nothing changed on a clean walk whose limbs swing past each other, and a
// joint's 1 m jump refused when it stays, let through when it comes back.
#include "core/mocap/naming/tracker_repair.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/mocap/naming/point_sets.h"

namespace motion {
namespace {

constexpr int64_t kFrames = 90;
constexpr double kRate = 30;

// A person walking along +x at 1 m/s: each joint at its height, left on +y, right on -y; arms and legs
// swing forward and back in opposite phase (the left and right hands and feet pass each other).
Trial walking_kinect() {
  const std::vector<std::string>& names = point_set_names(PointSet::kKinectV2);
  Trial t = Trial::empty(names, kFrames, kRate);
  for (int64_t f = 0; f < kFrames; ++f) {
    const double time = static_cast<double>(f) / kRate, x = time;
    for (std::size_t j = 0; j < names.size(); ++j) {
      const std::string& n = names[j];
      const bool left = n.find("Left") != std::string::npos, right = n.find("Right") != std::string::npos;
      const double side = left ? 1 : right ? -1 : 0;
      const bool limb = n.find("Hand") != std::string::npos || n.find("Wrist") != std::string::npos ||
                        n.find("Thumb") != std::string::npos || n.find("Ankle") != std::string::npos ||
                        n.find("Foot") != std::string::npos || n.find("Knee") != std::string::npos;
      const double swing = limb ? 0.3 * side * std::sin(2 * std::numbers::pi * time) : 0;
      const double height = n.find("Foot") != std::string::npos    ? 0.05
                            : n.find("Ankle") != std::string::npos ? 0.1
                            : n.find("Knee") != std::string::npos  ? 0.5
                            : n.find("Hip") != std::string::npos   ? 0.9
                            : n.find("Hand") != std::string::npos || n.find("Thumb") != std::string::npos
                                ? 0.8
                                : 1.3 + 0.01 * static_cast<double>(j);
      const double width = n.find("Shoulder") != std::string::npos || n.find("Elbow") != std::string::npos ||
                                   n.find("Wrist") != std::string::npos || n.find("Hand") != std::string::npos ||
                                   n.find("Thumb") != std::string::npos
                               ? 0.22
                               : 0.1;
      t.at(f, static_cast<int64_t>(j), 0) = x + swing + (n == "BOWL" ? 0.4 : 0);
      t.at(f, static_cast<int64_t>(j), 1) = side * width;
      t.at(f, static_cast<int64_t>(j), 2) = height;
    }
  }
  return t;
}

std::map<std::string, int> columns_of(const Trial& t) { return tracker_point_columns(t, PointSet::kKinectV2); }

// Exchanges the named left/right joints (all of them for "") in frames [from, to).
void swap_frames(Trial& t, int64_t from, int64_t to, const std::string& part = "") {
  const std::map<std::string, int> c = columns_of(t);
  for (const auto& [name, column] : c) {
    const std::size_t at = name.find("Left");
    if (at == std::string::npos || (!part.empty() && name.substr(0, at) != part)) continue;
    const int other = c.at(name.substr(0, at) + "Right");
    for (int64_t f = from; f < to; ++f)
      for (int a = 0; a < 3; ++a) std::swap(t.at(f, column, a), t.at(f, other, a));
  }
}

TEST(TrackerRepairTest, ACleanWalkWhoseLimbsPassEachOtherIsLeftAsItIs) {
  const Trial clean = walking_kinect();
  Trial repaired = clean;
  EXPECT_EQ(repair_tracker_sequence(repaired, PointSet::kKinectV2, columns_of(clean)).swapped_group_frames, 0);
  EXPECT_EQ(repaired.positions, clean.positions);
}

TEST(TrackerRepairTest, AWholeBodySwapIsSwappedBack) {
  const Trial clean = walking_kinect();
  Trial swapped = clean;
  swap_frames(swapped, 30, 39);
  const TrackerRepairReport r = repair_tracker_sequence(swapped, PointSet::kKinectV2, columns_of(clean));
  EXPECT_EQ(r.swapped_group_frames, 2 * 9);  // arms and legs, 9 frames
  EXPECT_EQ(swapped.positions, clean.positions);
}

TEST(TrackerRepairTest, OneLimbSwappedAloneIsSwappedBack) {
  const Trial clean = walking_kinect();
  Trial swapped = clean;
  swap_frames(swapped, 50, 56, "Knee");
  swap_frames(swapped, 50, 56, "Ankle");
  swap_frames(swapped, 50, 56, "Foot");
  swap_frames(swapped, 50, 56, "Hip");
  repair_tracker_sequence(swapped, PointSet::kKinectV2, columns_of(clean));
  EXPECT_EQ(swapped.positions, clean.positions);
}

TEST(TrackerRepairTest, ASequenceThatStartsInsideASwapIsSwappedWhereItWas) {
  const Trial clean = walking_kinect();
  Trial swapped = clean;
  swap_frames(swapped, 0, 12);
  repair_tracker_sequence(swapped, PointSet::kKinectV2, columns_of(clean));
  EXPECT_EQ(swapped.positions, clean.positions);
}

TEST(TrackerRepairTest, AStreamInChunksIsRepairedAsTheWholeSequence) {
  const Trial clean = walking_kinect();
  Trial swapped = clean;
  swap_frames(swapped, 28, 35);  // across the chunks' boundary at 30
  TrackerRepair repair(PointSet::kKinectV2, columns_of(clean));
  for (int64_t from = 0; from < kFrames; from += 30) {
    Trial chunk = Trial::empty(clean.marker_names, 30, kRate);
    std::copy_n(swapped.positions.begin() + from * clean.markers() * 3, chunk.positions.size(),
                chunk.positions.begin());
    repair.push(chunk);
    std::copy(chunk.positions.begin(), chunk.positions.end(), swapped.positions.begin() + from * clean.markers() * 3);
  }
  repair.finish();
  EXPECT_EQ(swapped.positions, clean.positions);
}

TEST(TrackerRepairTest, AJointThatJumpsAMetreAndStaysIsRefusedByName) {
  Trial t = walking_kinect();
  const int hand = columns_of(t).at("HandLeft");
  for (int64_t f = 40; f < kFrames; ++f) t.at(f, hand, 1) += 1.5;
  try {
    repair_tracker_sequence(t, PointSet::kKinectV2, columns_of(t));
    FAIL() << "no error";
  } catch (const TrackerJumpError& e) {
    EXPECT_NE(std::string(e.what()).find("positions: joint 'HandLeft' moves 1.50 m from frame 39 to 40"),
              std::string::npos)
        << e.what();
  }
}

TEST(TrackerRepairTest, AJumpAcrossDroppedFramesIsJudgedBySpeed) {
  Trial t = walking_kinect();
  const int hand = columns_of(t).at("HandLeft");
  for (int64_t f = 40; f < 43; ++f)
    for (int a = 0; a < 3; ++a) t.at(f, hand, a) = std::nan("");
  Trial slow = t;  // about 1.1 m over 4 frames (0.13 s): near 8 m/s, under the limit
  for (int64_t f = 43; f < kFrames; ++f) slow.at(f, hand, 1) += 1.1;
  EXPECT_NO_THROW(repair_tracker_sequence(slow, PointSet::kKinectV2, columns_of(t)));
  for (int64_t f = 43; f < kFrames; ++f) t.at(f, hand, 1) += 3;
  EXPECT_THROW(repair_tracker_sequence(t, PointSet::kKinectV2, columns_of(t)), TrackerJumpError);
}

TEST(TrackerRepairTest, AJumpThatComesBackIsLeftForSpikeRemovalAndOneAtTheEndStays) {
  Trial spike = walking_kinect();
  const int hand = columns_of(spike).at("HandRight");
  for (int64_t f = 40; f < 42; ++f) spike.at(f, hand, 1) += 1.5;
  const Trial before = spike;
  EXPECT_NO_THROW(repair_tracker_sequence(spike, PointSet::kKinectV2, columns_of(spike)));
  EXPECT_EQ(spike.positions, before.positions);
  Trial end = walking_kinect();
  end.at(kFrames - 1, hand, 1) += 1.5;
  EXPECT_THROW(repair_tracker_sequence(end, PointSet::kKinectV2, columns_of(end)), TrackerJumpError);
}

TEST(TrackerRepairTest, AJumpAtAChunksEndThatStaysIsRefusedInTheNextChunk) {
  const Trial t = walking_kinect();
  const int foot = columns_of(t).at("FootLeft");
  TrackerRepair repair(PointSet::kKinectV2, columns_of(t));
  Trial first = Trial::empty(t.marker_names, 30, kRate), second = first;
  std::copy_n(t.positions.begin(), first.positions.size(), first.positions.begin());
  std::copy_n(t.positions.begin() + static_cast<std::ptrdiff_t>(first.positions.size()), second.positions.size(),
              second.positions.begin());
  first.at(29, foot, 0) += 2;
  for (int64_t f = 0; f < 30; ++f) second.at(f, foot, 0) += 2;
  EXPECT_NO_THROW(repair.push(first));
  EXPECT_THROW(repair.push(second), TrackerJumpError);
}

TEST(TrackerRepairTest, CanonicalFromJointsRepairsBeforePlacingTheVirtualMarkers) {
  const Trial clean = walking_kinect();
  Trial swapped = clean;
  swap_frames(swapped, 30, 39);
  EXPECT_EQ(canonical_from_joints(swapped, PointSet::kKinectV2).positions,
            canonical_from_joints(clean, PointSet::kKinectV2).positions);
}

}  // namespace
}  // namespace motion
