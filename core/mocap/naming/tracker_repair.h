// Repairs and checks of a body tracker's joints before they become virtual
// markers (point_sets.h), for the two faults trackers are known for:
//
//  - left/right swaps: the tracker takes the person's left limbs for the
//    right ones (all of them, as Kinect does when it loses the facing, or one
//    limb, as single-camera pose estimators do) for some frames. Each limb
//    group (arms, legs, and for MediaPipe the face) is tracked from frame to
//    frame: where its left and right points exchanged fit the last positions
//    seen clearly better than as labelled (kSwapCostRatio of the squared
//    distances, and more than the tracker's noise), the group is swapped
//    back. Over a whole sequence a group swapped in most of its frames is
//    taken to have started inside a swap and is swapped in the others
//    instead.
//  - a joint that jumps more than kMaxJointJumpM between two samples, and
//    faster than kMaxJointSpeedMps (feet peak near 5 m/s in walking; 1 m in
//    one frame is 15 m/s at 15 Hz), is a tracking fault. One that comes
//    back within kJumpReturnS (or 3 frames) is a spike, left for spike
//    removal (sample_spikes.h) on the virtual markers; one that stays (the
//    tracker switched to another person or object) is refused:
//    TrackerJumpError names the joint, the frames and the distance.
//
// The state carries over from one chunk of a stream to the next, so a
// stream is repaired as the whole sequence would be, except the whole
// sequence's after-the-fact swap of a group that began swapped.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/mocap/trial.h"

namespace motion {

enum class PointSet;

inline constexpr double kMaxJointJumpM = 1.0;
inline constexpr double kMaxJointSpeedMps = 10.0;
inline constexpr double kJumpReturnS = 0.25;
inline constexpr double kSwapCostRatio = 0.5;
inline constexpr double kSwapNoiseM = 0.03;

class TrackerJumpError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct TrackerRepairReport {
  int64_t swapped_group_frames = 0;  // (group, frame) pairs swapped back
};

class TrackerRepair {
 public:
  // `columns`: each of the set's point names present in the trials to its column.
  TrackerRepair(PointSet set, const std::map<std::string, int>& columns);

  // Repairs `chunk`'s frames in place, continuing from earlier chunks; throws TrackerJumpError for a jump
  // that stayed (decided up to kJumpReturnS after it, possibly in a later chunk).
  void push(Trial& chunk);
  // The end of the sequence: a jump still waiting for its return stayed.
  void finish() const;
  const TrackerRepairReport& report() const { return report_; }
  // The columns it was made with.
  const std::map<std::string, int>& columns() const { return columns_; }

 private:
  struct Group {
    std::vector<std::pair<int, int>> pairs;  // left and right columns
    int64_t swapped_frames = 0;              // frames swapped back
    int64_t decided_frames = 0;              // frames where left and right could be told apart
  };
  struct Jump {
    bool pending = false;
    Eigen::Vector3d before = Eigen::Vector3d::Zero();
    int64_t from_frame = 0, to_frame = 0, frames_left = 0;
    double distance_m = 0;
  };
  void repair_swaps(Trial& chunk, int64_t f);
  void check_jumps(const Trial& chunk, int64_t f);

  std::map<std::string, int> columns_;
  std::vector<std::string> names_;  // [column]
  std::vector<Group> groups_;
  std::vector<Eigen::Vector3d> last_;  // [column] last present position (NaN before any)
  std::vector<int64_t> last_frame_;    // [column] its frame, -1 before any
  std::vector<Jump> jumps_;            // [column]
  int64_t frames_seen_ = 0;
  int64_t return_frames_ = 3;
  double rate_hz_ = 0;
  TrackerRepairReport report_;

  friend TrackerRepairReport repair_tracker_sequence(Trial&, PointSet, const std::map<std::string, int>&);
};

// A whole sequence: push and finish, then each group swapped back in more than half of the frames where it
// could be told apart is swapped in the others instead.
TrackerRepairReport repair_tracker_sequence(Trial& tracker, PointSet set, const std::map<std::string, int>& columns);

}  // namespace motion
