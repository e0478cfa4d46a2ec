// A markerless tracker's errors on one frame's exact points (the effects and
// their options are described in tracker_trial.h): noise growing with the
// distance from the camera and behind the torso or the bowl, the bowl
// detector's noise, frames without a body, frames without a bowl, left/right
// confusions and lost limbs. The confusions and lost limbs last several
// frames, so an instance keeps their state from one frame to the next.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/random/random.h"
#include "core/sim/body_kinematics.h"
#include "core/sim/tracker_trial.h"

namespace motion::sim {

// Where the camera stands: camera_distance_m in front of `start` (the
// participant's start position, facing direction `yaw`), camera_height_m high.
Eigen::Vector3d tracker_camera(const TrackerOptions& options, const Eigen::Vector2d& start, double yaw);
// The camera of a trial: in front of its body's start position.
Eigen::Vector3d tracker_camera(const TrackerOptions& options, const BodyKinematics& body);

class TrackerEffects {
 public:
  // options.point_set must be a tracker's set; throws std::invalid_argument otherwise.
  TrackerEffects(const TrackerOptions& options, const Eigen::Vector3d& camera);

  // The errors of one frame on `points` (point_set_names order, BOWL last):
  // gaps are NaN. Returns false when the frame has no body (every point a gap).
  bool apply(std::vector<Eigen::Vector3d>& points, RandomStream& rng);

 private:
  struct Episode {
    int64_t frames_left = 0;
    int limb = 0;
  };
  void add_noise(std::vector<Eigen::Vector3d>& points, RandomStream& rng) const;
  void start_episode(Episode& e, double rate_hz, double lo, double hi, RandomStream& rng) const;

  TrackerOptions o_;
  Eigen::Vector3d camera_;
  std::vector<int> mirror_;                // point -> its left/right counterpart (itself when central)
  std::array<int, 4> torso_{};             // left hip, right hip, left shoulder, right shoulder
  std::array<std::vector<int>, 4> limbs_;  // the points each limb takes with it when it is lost
  Episode swap_, lost_;
};

}  // namespace motion::sim
