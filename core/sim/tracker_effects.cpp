#include "core/sim/tracker_effects.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace motion::sim {
namespace {

using Eigen::Vector3d;

// Indices of the set's points by name, and which points are whose.
struct PointIndex {
  std::vector<std::string> names;
  int find(const std::string& name) const {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) throw std::logic_error("tracker point set has no point " + name);
    return static_cast<int>(it - names.begin());
  }
  // "Left"/"Right" (Kinect) or "left_"/"right_" (MediaPipe) in a name, swapped.
  static std::string mirrored(const std::string& n) {
    for (const auto& [a, b] : {std::pair<std::string, std::string>{"Left", "Right"},
                               {"Right", "Left"},
                               {"left_", "right_"},
                               {"right_", "left_"},
                               {"_left", "_right"},
                               {"_right", "_left"}}) {
      const std::size_t at = n.find(a);
      if (at != std::string::npos) return n.substr(0, at) + b + n.substr(at + a.size());
    }
    return n;
  }
};

// The points a lost limb takes with it: limb 0-1 the left and right arm, 2-3 the legs.
std::vector<int> limb_points(const PointIndex& index, PointSet set, int limb) {
  const bool kinect = set == PointSet::kKinectV2;
  const bool left = limb % 2 == 0;
  std::vector<std::string> parts;
  if (limb < 2) {
    parts = kinect ? std::vector<std::string>{"Elbow", "Wrist", "Hand", "HandTip", "Thumb"}
                   : std::vector<std::string>{"elbow", "wrist", "pinky", "index", "thumb"};
  } else {
    parts = kinect ? std::vector<std::string>{"Knee", "Ankle", "Foot"}
                   : std::vector<std::string>{"knee", "ankle", "heel", "foot_index"};
  }
  std::vector<int> out;
  for (const std::string& part : parts)
    out.push_back(index.find(kinect ? part + (left ? "Left" : "Right") : (left ? "left_" : "right_") + part));
  return out;
}

// Distance of point p from the segment a-b.
double segment_distance(const Vector3d& p, const Vector3d& a, const Vector3d& b) {
  const Vector3d ab = b - a;
  const double u = std::clamp((p - a).dot(ab) / std::max(1e-12, ab.squaredNorm()), 0.0, 1.0);
  return (a + u * ab - p).norm();
}

// Whether the line of sight from the camera to `p` passes the torso (a 0.13 m capsule around its axis) or the
// bowl (0.15 m around its centre) before reaching p.
bool occluded(const Vector3d& camera, const Vector3d& p, const Vector3d& torso_low, const Vector3d& torso_high,
              const Vector3d& bowl) {
  const double range = (p - camera).norm();
  for (int k = 1; k < 20; ++k) {
    const Vector3d q = camera + (static_cast<double>(k) / 20.0) * (p - camera);
    if ((p - q).norm() < 0.08) break;  // the point's own surroundings do not hide it
    if (segment_distance(q, torso_low, torso_high) < 0.13 || (std::isfinite(bowl.x()) && (q - bowl).norm() < 0.15))
      return (q - camera).norm() < range;
  }
  return false;
}

}  // namespace

Vector3d tracker_camera(const TrackerOptions& o, const Eigen::Vector2d& start, double yaw) {
  return {start.x() + o.camera_distance_m * std::cos(yaw), start.y() + o.camera_distance_m * std::sin(yaw),
          o.camera_height_m};
}

Vector3d tracker_camera(const TrackerOptions& o, const BodyKinematics& body) {
  return tracker_camera(o, body.pivot(0), body.pelvis_yaw(0));
}

TrackerEffects::TrackerEffects(const TrackerOptions& o, const Vector3d& camera) : o_(o), camera_(camera) {
  if (o.point_set == PointSet::kMarkers) throw std::invalid_argument("tracker effects: no tracker point set");
  const PointIndex index{point_set_names(o.point_set)};
  for (int limb = 0; limb < 4; ++limb) limbs_[static_cast<std::size_t>(limb)] = limb_points(index, o.point_set, limb);
  for (const std::string& n : index.names) mirror_.push_back(index.find(PointIndex::mirrored(n)));
  const bool kinect = o.point_set == PointSet::kKinectV2;
  torso_ = {index.find(kinect ? "HipLeft" : "left_hip"), index.find(kinect ? "HipRight" : "right_hip"),
            index.find(kinect ? "ShoulderLeft" : "left_shoulder"),
            index.find(kinect ? "ShoulderRight" : "right_shoulder")};
}

// Noise, occlusion and the bowl's detection noise for one frame's exact points.
void TrackerEffects::add_noise(std::vector<Vector3d>& points, RandomStream& rng) const {
  const std::size_t bowl = points.size() - 1;
  const Vector3d low = (points[torso_[0]] + points[torso_[1]]) / 2, high = (points[torso_[2]] + points[torso_[3]]) / 2;
  const Vector3d bowl_centre = points[bowl];
  for (std::size_t j = 0; j < points.size(); ++j) {
    double sd = o_.bowl_noise_m;
    if (j != bowl) {
      const double distance = (points[j] - camera_).norm();
      sd = o_.noise_m * (1 + o_.noise_growth_per_m * std::max(0.0, distance - o_.reference_distance_m));
      if (occluded(camera_, points[j], low, high, bowl_centre)) sd *= o_.occluded_noise_factor;
      sd = std::min(sd, o_.max_noise_m);
    }
    for (int a = 0; a < 3; ++a) points[j][a] += sd * rng.normal();
  }
}

// Starts an episode with probability rate_hz / frame rate per frame, lasting [lo, hi] s.
void TrackerEffects::start_episode(Episode& e, double rate_hz, double lo, double hi, RandomStream& rng) const {
  if (e.frames_left > 0 || rate_hz <= 0 || !rng.bernoulli(rate_hz / o_.rate_hz)) return;
  e.frames_left = std::max<int64_t>(1, std::llround(rng.uniform(lo, hi) * o_.rate_hz));
  e.limb = static_cast<int>(rng.below(4));
}

bool TrackerEffects::apply(std::vector<Vector3d>& points, RandomStream& rng) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  add_noise(points, rng);
  const bool dropped = rng.bernoulli(o_.drop_fraction), bowl_missed = rng.bernoulli(o_.bowl_drop_fraction);
  start_episode(swap_, o_.swap_rate_hz, 0.1, 0.4, rng);
  start_episode(lost_, o_.lost_limb_rate_hz, 0.2, 1.0, rng);
  if (swap_.frames_left > 0) {
    const std::vector<Vector3d> exact = points;
    for (std::size_t j = 0; j < points.size(); ++j) points[j] = exact[static_cast<std::size_t>(mirror_[j])];
    --swap_.frames_left;
  }
  if (lost_.frames_left > 0) {
    for (const int j : limbs_[static_cast<std::size_t>(lost_.limb)])
      points[static_cast<std::size_t>(j)].setConstant(nan);
    --lost_.frames_left;
  }
  if (bowl_missed) points.back().setConstant(nan);
  if (dropped)
    for (Vector3d& p : points) p.setConstant(nan);
  return !dropped;
}

}  // namespace motion::sim
