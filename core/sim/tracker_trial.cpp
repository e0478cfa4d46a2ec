#include "core/sim/tracker_trial.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/random/random.h"
#include "core/sim/strategy.h"
#include "core/sim/tracker_effects.h"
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
  TrackerEffects effects(o, tracker_camera(o, body));
  const double duration = static_cast<double>(plan.frames - 1) / plan.rate_hz;
  const auto frames = static_cast<int64_t>(std::floor(duration * o.rate_hz)) + 1;
  Trial trial = Trial::empty(point_set_names(o.point_set), frames, o.rate_hz);
  trial.id = trial_stem(participant.id, condition);
  trial.labels = condition.labels(participant.id);
  trial.labels.strategy = strategy_label(plan.annotated_strategy);
  RandomStream rng(derive_seed(plan.noise_seed, kTrackerStream));
  double previous = -1;
  for (int64_t f = 0; f < frames; ++f) {
    const double nominal = static_cast<double>(f) / o.rate_hz;
    // The frame's actual time; a tracker's frame times increase, so jitter never reorders two frames.
    const double t = std::max(std::clamp(nominal + o.jitter_s * rng.normal(), 0.0, duration), previous + 1e-4);
    trial.timestamps_s.push_back(t);
    previous = t;
    std::vector<Vector3d> points = tracker_joints(body, participant, plan, o.point_set, t);
    effects.apply(points, rng);
    for (std::size_t j = 0; j < points.size(); ++j)
      for (int a = 0; a < 3; ++a) trial.at(f, static_cast<int64_t>(j), a) = points[j][a];
  }
  return trial;
}

}  // namespace motion::sim
