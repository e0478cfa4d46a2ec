#include "core/mocap/naming/tracker_repair.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/mocap/naming/point_sets.h"

namespace motion {
namespace {

using Eigen::Vector3d;

// Each set's limb groups as left/right name pairs.
std::vector<std::vector<std::pair<std::string, std::string>>> limb_groups(PointSet set) {
  const auto kinect = [](std::vector<std::string> parts) {
    std::vector<std::pair<std::string, std::string>> pairs;
    for (const std::string& p : parts) pairs.emplace_back(p + "Left", p + "Right");
    return pairs;
  };
  const auto mediapipe = [](std::vector<std::string> parts) {
    std::vector<std::pair<std::string, std::string>> pairs;
    for (const std::string& p : parts) pairs.emplace_back("left_" + p, "right_" + p);
    return pairs;
  };
  if (set == PointSet::kKinectV2) {
    return {kinect({"Shoulder", "Elbow", "Wrist", "Hand", "HandTip", "Thumb"}),
            kinect({"Hip", "Knee", "Ankle", "Foot"})};
  }
  auto face = mediapipe({"eye_inner", "eye", "eye_outer", "ear"});
  face.emplace_back("mouth_left", "mouth_right");
  return {face, mediapipe({"shoulder", "elbow", "wrist", "pinky", "index", "thumb"}),
          mediapipe({"hip", "knee", "ankle", "heel", "foot_index"})};
}

Vector3d point(const Trial& t, int64_t f, int c) { return {t.at(f, c, 0), t.at(f, c, 1), t.at(f, c, 2)}; }

void exchange(Trial& t, int64_t f, int a, int b) {
  for (int axis = 0; axis < 3; ++axis) std::swap(t.at(f, a, axis), t.at(f, b, axis));
}

std::string metres(double m) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", m);
  return text;
}

std::string jump_error(const std::string& joint, double distance_m, int64_t from_frame, int64_t to_frame,
                       const std::string& when) {
  return "positions: joint '" + joint + "' moves " + metres(distance_m) + " m from frame " +
         std::to_string(from_frame) + " to " + std::to_string(to_frame) + " and does not come back " + when +
         " (a joint moves at most " + metres(kMaxJointJumpM) + " m, or " + metres(kMaxJointSpeedMps) +
         " m/s, between two samples)";
}

}  // namespace

TrackerRepair::TrackerRepair(PointSet set, const std::map<std::string, int>& columns) : columns_(columns) {
  int width = 0;
  for (const auto& [name, column] : columns) width = std::max(width, column + 1);
  names_.resize(static_cast<std::size_t>(width));
  for (const auto& [name, column] : columns) names_[static_cast<std::size_t>(column)] = name;
  for (const auto& pairs : limb_groups(set)) {
    Group g;
    for (const auto& [left, right] : pairs) {
      const auto l = columns.find(left), r = columns.find(right);
      if (l != columns.end() && r != columns.end()) g.pairs.emplace_back(l->second, r->second);
    }
    if (!g.pairs.empty()) groups_.push_back(std::move(g));
  }
  last_.assign(names_.size(), Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()));
  last_frame_.assign(names_.size(), -1);
  jumps_.resize(names_.size());
}

void TrackerRepair::push(Trial& chunk) {
  if (chunk.markers() < static_cast<int64_t>(names_.size())) {
    throw std::invalid_argument("tracker repair: the chunk has fewer points than its columns");
  }
  rate_hz_ = chunk.frame_rate_hz;
  return_frames_ = std::max<int64_t>(3, static_cast<int64_t>(std::ceil(kJumpReturnS * rate_hz_)));
  for (int64_t f = 0; f < chunk.frames; ++f) {
    repair_swaps(chunk, f);
    check_jumps(chunk, f);
    for (std::size_t c = 0; c < names_.size(); ++c) {
      if (!chunk.present(f, static_cast<int64_t>(c))) continue;
      last_[c] = point(chunk, f, static_cast<int>(c));
      last_frame_[c] = frames_seen_ + f;
    }
  }
  frames_seen_ += chunk.frames;
}

// A group swaps back where its points exchanged fit the last positions clearly better than as labelled.
void TrackerRepair::repair_swaps(Trial& chunk, int64_t f) {
  for (Group& g : groups_) {
    double keep = 0, swap = 0;
    int pairs = 0;
    for (const auto& [l, r] : g.pairs) {
      const auto li = static_cast<std::size_t>(l), ri = static_cast<std::size_t>(r);
      if (!chunk.present(f, l) || !chunk.present(f, r) || last_frame_[li] < 0 || last_frame_[ri] < 0) continue;
      const Vector3d left = point(chunk, f, l), right = point(chunk, f, r);
      keep += (left - last_[li]).squaredNorm() + (right - last_[ri]).squaredNorm();
      swap += (right - last_[li]).squaredNorm() + (left - last_[ri]).squaredNorm();
      ++pairs;
    }
    if (pairs == 0) continue;
    ++g.decided_frames;
    if (swap < kSwapCostRatio * keep && keep > 2 * pairs * kSwapNoiseM * kSwapNoiseM) {
      for (const auto& [l, r] : g.pairs) exchange(chunk, f, l, r);
      ++g.swapped_frames;
      ++report_.swapped_group_frames;
    }
  }
}

// A jump beyond kMaxJointJumpM between neighbouring frames waits return_frames_ for its return.
void TrackerRepair::check_jumps(const Trial& chunk, int64_t f) {
  const int64_t frame = frames_seen_ + f;
  for (std::size_t c = 0; c < names_.size(); ++c) {
    Jump& j = jumps_[c];
    const bool here = chunk.present(f, static_cast<int64_t>(c));
    if (j.pending) {
      if (here && (point(chunk, f, static_cast<int>(c)) - j.before).norm() <= kMaxJointJumpM) {
        j.pending = false;
      } else if (--j.frames_left <= 0) {
        throw TrackerJumpError(
            jump_error(names_[c], j.distance_m, j.from_frame, j.to_frame, "within " + metres(kJumpReturnS) + " s"));
      }
      continue;
    }
    if (!here || last_frame_[c] < 0) continue;
    const double elapsed_s = static_cast<double>(frame - last_frame_[c]) / rate_hz_;
    const double d = (point(chunk, f, static_cast<int>(c)) - last_[c]).norm();
    if (d > std::max(kMaxJointJumpM, kMaxJointSpeedMps * elapsed_s))
      j = {true, last_[c], last_frame_[c], frame, return_frames_, d};
  }
}

void TrackerRepair::finish() const {
  for (std::size_t c = 0; c < jumps_.size(); ++c) {
    const Jump& j = jumps_[c];
    if (j.pending)
      throw TrackerJumpError(jump_error(names_[c], j.distance_m, j.from_frame, j.to_frame, "before the sequence ends"));
  }
}

TrackerRepairReport repair_tracker_sequence(Trial& tracker, PointSet set, const std::map<std::string, int>& columns) {
  TrackerRepair repair(set, columns);
  repair.push(tracker);
  repair.finish();
  for (const TrackerRepair::Group& g : repair.groups_) {
    if (2 * g.swapped_frames <= g.decided_frames) continue;
    for (int64_t f = 0; f < tracker.frames; ++f)
      for (const auto& [l, r] : g.pairs) exchange(tracker, f, l, r);
    repair.report_.swapped_group_frames += tracker.frames - 2 * g.swapped_frames;
  }
  return repair.report_;
}

}  // namespace motion
