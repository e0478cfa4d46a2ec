#include "core/sim/tracker_session.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "core/random/random.h"
#include "core/sim/body_kinematics.h"
#include "core/sim/tracker_effects.h"
#include "core/sim/tracker_joints.h"

namespace motion::sim {
namespace {

using Eigen::Vector3d;

// The session tracker's draws: a stream of the session's seed of its own.
constexpr uint64_t kSessionTrackerStream = 0x73657373696f6e;  // "session"

// Trial i's exact joints at the plan's rate and frame count (those of its marker trial).
Trial exact_joint_trial(const CorpusPlan& plan, std::size_t i, PointSet set) {
  const TrialPlan tp = plan_corpus_trial(plan, i);
  const TrialCondition& c = plan.trials.at(i);
  const Participant& p = plan.participant_of(c);
  const BodyKinematics body(p, tp);
  Trial t = Trial::empty(point_set_names(set), tp.frames, tp.rate_hz);
  t.id = trial_stem(p.id, c);
  for (int64_t f = 0; f < tp.frames; ++f) {
    const std::vector<Vector3d> points = tracker_joints(body, p, tp, set, static_cast<double>(f) / tp.rate_hz);
    for (std::size_t j = 0; j < points.size(); ++j)
      for (int a = 0; a < 3; ++a) t.at(f, static_cast<int64_t>(j), a) = points[j][a];
  }
  return t;
}

// The points of `t` at time `s` (seconds from its first frame), linearly interpolated.
std::vector<Vector3d> points_at(const Trial& t, double s) {
  const double x = std::clamp(s * t.frame_rate_hz, 0.0, static_cast<double>(t.frames - 1));
  const auto f = std::min(static_cast<int64_t>(x), t.frames - 2 < 0 ? 0 : t.frames - 2);
  const int64_t g = std::min(f + 1, t.frames - 1);
  const double u = x - static_cast<double>(f);
  std::vector<Vector3d> out(static_cast<std::size_t>(t.markers()));
  for (int64_t m = 0; m < t.markers(); ++m)
    for (int a = 0; a < 3; ++a) out[static_cast<std::size_t>(m)][a] = (1 - u) * t.at(f, m, a) + u * t.at(g, m, a);
  return out;
}

}  // namespace

Trial track_recording(const Trial& exact, const TrackerOptions& o, const Vector3d& camera, uint64_t seed) {
  check_tracker_options(o);
  if (exact.frames < 1) throw std::invalid_argument("track_recording: no frames");
  TrackerEffects effects(o, camera);
  const double duration = static_cast<double>(exact.frames - 1) / exact.frame_rate_hz;
  const auto frames = static_cast<int64_t>(std::floor(duration * o.rate_hz)) + 1;
  Trial out = Trial::empty(exact.marker_names, frames, o.rate_hz);
  out.id = exact.id;
  out.timestamps_s.resize(static_cast<std::size_t>(frames));
  RandomStream rng(seed);
  double previous = -1;
  for (int64_t f = 0; f < frames; ++f) {
    const double nominal = static_cast<double>(f) / o.rate_hz;
    // A tracker's frame times increase: jitter never reorders two frames.
    const double t = std::max(std::clamp(nominal + o.jitter_s * rng.normal(), 0.0, duration), previous + 1e-4);
    std::vector<Vector3d> points = points_at(exact, t);
    effects.apply(points, rng);
    for (std::size_t j = 0; j < points.size(); ++j)
      for (int a = 0; a < 3; ++a) out.at(f, static_cast<int64_t>(j), a) = points[j][a];
    out.timestamps_s[static_cast<std::size_t>(f)] = t;
    previous = t;
  }
  return out;
}

Session simulate_tracker_session(const CorpusPlan& plan, int participant, const SessionOptions& options) {
  const TrackerOptions& o = plan.config.tracker;
  if (o.point_set == PointSet::kMarkers) throw std::invalid_argument("simulate_tracker_session: no tracker point set");
  CorpusPlan markers = plan;
  markers.config.tracker.point_set = PointSet::kMarkers;
  const Session layout = simulate_session(markers, participant, options);
  std::vector<Trial> joints;
  for (std::size_t i = 0; i < plan.trials.size() && joints.size() < layout.placements.size(); ++i)
    if (plan.trials[i].participant == participant) joints.push_back(exact_joint_trial(plan, i, o.point_set));
  const Trial exact = join_like(joints, layout, options);
  const std::size_t first =
      static_cast<std::size_t>(std::find_if(plan.trials.begin(), plan.trials.end(),
                                            [&](const TrialCondition& c) { return c.participant == participant; }) -
                               plan.trials.begin());
  const Vector3d camera =
      tracker_camera(o, BodyKinematics(plan.participant_of(plan.trials[first]), plan_corpus_trial(plan, first)));
  const uint64_t seed = derive_stream_seed(options.seed, kSessionTrackerStream, static_cast<uint64_t>(participant), 0);
  Session s{track_recording(exact, o, camera, seed), layout.carries, layout.placements};
  s.recording.id = layout.recording.id;
  for (SessionCarry& c : s.carries) {
    c.first_frame = static_cast<int64_t>(std::llround(c.start_s * o.rate_hz));
    c.last_frame = std::min<int64_t>(std::llround(c.end_s * o.rate_hz), s.recording.frames - 1);
  }
  return s;
}

}  // namespace motion::sim
