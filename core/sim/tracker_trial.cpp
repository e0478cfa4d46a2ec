#include "core/sim/tracker_trial.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/random/random.h"
#include "core/sim/strategy.h"
#include "core/sim/tracker_joints.h"

namespace motion::sim {
namespace {

using Eigen::Vector3d;

// The tracker's draws: a stream of the plan's noise seed of its own, apart from the markers' noise.
constexpr uint64_t kTrackerStream = 0x747261636b6572;  // "tracker"

void check_range(double value, double lo, double hi, const char* name) {
  if (!std::isfinite(value) || value < lo || value > hi) {
    std::ostringstream message;
    message << "tracker " << name << ": must be in [" << lo << ", " << hi << "] (got " << value << ")";
    throw std::invalid_argument(message.str());
  }
}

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

// A left/right confusion or a lost limb in progress: frames left, and which limb.
struct Episode {
  int64_t frames_left = 0;
  int limb = 0;
};

// Starts an episode with probability rate_hz / frame rate per frame, lasting [lo, hi] s.
void maybe_start(Episode& e, double rate_hz, double frame_rate, double lo, double hi, RandomStream& rng) {
  if (e.frames_left > 0 || rate_hz <= 0 || !rng.bernoulli(rate_hz / frame_rate)) return;
  e.frames_left = std::max<int64_t>(1, std::llround(rng.uniform(lo, hi) * frame_rate));
  e.limb = static_cast<int>(rng.below(4));
}

struct TrackerFrameContext {
  const TrackerOptions& o;
  PointIndex index;
  std::vector<int> mirror;                // point -> its left/right counterpart (itself when central)
  std::array<int, 4> torso;               // left hip, right hip, left shoulder, right shoulder
  std::array<std::vector<int>, 4> limbs;  // the points each limb takes with it when it is lost
  Vector3d camera;
};

// Noise, occlusion and the bowl's detection for one frame's exact points.
void add_noise(const TrackerFrameContext& c, std::vector<Vector3d>& points, RandomStream& rng) {
  const std::size_t bowl = points.size() - 1;
  const Vector3d low = (points[c.torso[0]] + points[c.torso[1]]) / 2,
                 high = (points[c.torso[2]] + points[c.torso[3]]) / 2;
  const Vector3d bowl_centre = points[bowl];
  for (std::size_t j = 0; j < points.size(); ++j) {
    double sd = c.o.bowl_noise_m;
    if (j != bowl) {
      const double distance = (points[j] - c.camera).norm();
      sd = c.o.noise_m * (1 + c.o.noise_growth_per_m * std::max(0.0, distance - c.o.reference_distance_m));
      if (occluded(c.camera, points[j], low, high, bowl_centre)) sd *= c.o.occluded_noise_factor;
      sd = std::min(sd, c.o.max_noise_m);
    }
    for (int a = 0; a < 3; ++a) points[j][a] += sd * rng.normal();
  }
}

TrackerFrameContext frame_context(const TrackerOptions& o, const BodyKinematics& body) {
  TrackerFrameContext c{o, {point_set_names(o.point_set)}, {}, {}, {}, {}};
  for (int limb = 0; limb < 4; ++limb)
    c.limbs[static_cast<std::size_t>(limb)] = limb_points(c.index, o.point_set, limb);
  for (const std::string& n : c.index.names) c.mirror.push_back(c.index.find(PointIndex::mirrored(n)));
  const bool kinect = o.point_set == PointSet::kKinectV2;
  c.torso = {c.index.find(kinect ? "HipLeft" : "left_hip"), c.index.find(kinect ? "HipRight" : "right_hip"),
             c.index.find(kinect ? "ShoulderLeft" : "left_shoulder"),
             c.index.find(kinect ? "ShoulderRight" : "right_shoulder")};
  const Eigen::Vector2d start = body.pivot(0);
  const double yaw = body.pelvis_yaw(0);
  c.camera = Vector3d(start.x() + o.camera_distance_m * std::cos(yaw), start.y() + o.camera_distance_m * std::sin(yaw),
                      o.camera_height_m);
  return c;
}

}  // namespace

void check_tracker_options(const TrackerOptions& o) {
  check_range(o.rate_hz, 1, 240, "rate_hz");
  for (const auto& [v, name] :
       {std::pair{o.noise_m, "noise_m"}, {o.max_noise_m, "max_noise_m"}, {o.bowl_noise_m, "bowl_noise_m"}})
    check_range(v, 0, 0.2, name);
  check_range(o.reference_distance_m, 0, 10, "reference_distance_m");
  check_range(o.noise_growth_per_m, 0, 10, "noise_growth_per_m");
  check_range(o.occluded_noise_factor, 1, 10, "occluded_noise_factor");
  check_range(o.jitter_s, 0, 0.1, "jitter_s");
  for (const auto& [v, name] :
       {std::pair{o.drop_fraction, "drop_fraction"}, {o.bowl_drop_fraction, "bowl_drop_fraction"}})
    check_range(v, 0, 0.5, name);
  check_range(o.swap_rate_hz, 0, 10, "swap_rate_hz");
  check_range(o.lost_limb_rate_hz, 0, 10, "lost_limb_rate_hz");
  check_range(o.camera_distance_m, 0.5, 10, "camera_distance_m");
  check_range(o.camera_height_m, 0, 3, "camera_height_m");
}

Trial render_tracker_trial(const Participant& participant, const TrialCondition& condition, const TrialPlan& plan,
                           const TrackerOptions& o) {
  check_tracker_options(o);
  if (o.point_set == PointSet::kMarkers) throw std::invalid_argument("render_tracker_trial: no tracker point set");
  const BodyKinematics body(participant, plan);
  const TrackerFrameContext c = frame_context(o, body);
  const double duration = static_cast<double>(plan.frames - 1) / plan.rate_hz;
  const auto frames = static_cast<int64_t>(std::floor(duration * o.rate_hz)) + 1;
  Trial trial = Trial::empty(c.index.names, frames, o.rate_hz);
  trial.id = trial_stem(participant.id, condition);
  trial.labels = condition.labels(participant.id);
  trial.labels.strategy = strategy_label(plan.annotated_strategy);
  RandomStream rng(derive_seed(plan.noise_seed, kTrackerStream));
  Episode swap, lost;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int64_t f = 0; f < frames; ++f) {
    const double nominal = static_cast<double>(f) / o.rate_hz;
    const double t = std::clamp(nominal + o.jitter_s * rng.normal(), 0.0, duration);
    std::vector<Vector3d> points = tracker_joints(body, participant, plan, o.point_set, t);
    add_noise(c, points, rng);
    const bool dropped = rng.bernoulli(o.drop_fraction), bowl_missed = rng.bernoulli(o.bowl_drop_fraction);
    maybe_start(swap, o.swap_rate_hz, o.rate_hz, 0.1, 0.4, rng);
    maybe_start(lost, o.lost_limb_rate_hz, o.rate_hz, 0.2, 1.0, rng);
    if (swap.frames_left > 0) {
      const std::vector<Vector3d> exact = points;
      for (std::size_t j = 0; j < points.size(); ++j) points[j] = exact[static_cast<std::size_t>(c.mirror[j])];
      --swap.frames_left;
    }
    if (lost.frames_left > 0) {
      for (const int j : c.limbs[static_cast<std::size_t>(lost.limb)])
        points[static_cast<std::size_t>(j)].setConstant(nan);
      --lost.frames_left;
    }
    if (bowl_missed) points.back().setConstant(nan);
    for (std::size_t j = 0; j < points.size(); ++j)
      for (int a = 0; a < 3; ++a) trial.at(f, static_cast<int64_t>(j), a) = dropped ? nan : points[j][a];
  }
  return trial;
}

}  // namespace motion::sim
