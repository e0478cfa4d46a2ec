#include "core/sim/trial_simulator.h"

#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "core/mocap/naming/markers.h"
#include "core/sim/body_kinematics.h"

namespace motion::sim {

Trial render_trial(const Participant& participant, const TrialCondition& condition, const TrialPlan& plan,
                   double noise_m) {
  std::vector<std::string> names;
  names.reserve(kMarkerCount);
  for (auto n : kMarkerNames) names.emplace_back(n);
  Trial trial = Trial::empty(std::move(names), plan.frames, plan.rate_hz);
  trial.id = trial_stem(participant.id, condition);
  trial.labels = condition.labels(participant.id);
  trial.labels.strategy = strategy_label(plan.annotated_strategy);

  const BodyKinematics kin(participant, plan);
  RandomStream noise(plan.noise_seed);
  for (int64_t f = 0; f < plan.frames; ++f) {
    const MarkerFrame m = kin.markers(static_cast<double>(f) / plan.rate_hz);
    for (int k = 0; k < kMarkerCount; ++k)
      for (int a = 0; a < 3; ++a)
        trial.at(f, k, a) = m[static_cast<std::size_t>(k)][a] + (noise_m > 0 ? noise_m * noise.normal() : 0.0);
  }
  for (const MarkerGlitch& g : plan.glitches) {
    for (int64_t f = g.first_frame; f < g.first_frame + g.frames && f < plan.frames; ++f) {
      for (int a = 0; a < 3; ++a) {
        if (g.kind == MarkerGlitch::Kind::kSwap)
          std::swap(trial.at(f, g.marker, a), trial.at(f, g.other, a));
        else
          trial.at(f, g.marker, a) += g.offset[a];
      }
    }
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const MarkerGap& g : plan.gaps)
    for (int64_t f = g.first_frame; f < g.first_frame + g.frames && f < plan.frames; ++f)
      for (int a = 0; a < 3; ++a) trial.at(f, g.marker, a) = nan;
  if (condition.c7_missing)
    for (int64_t f = 0; f < plan.frames; ++f)
      for (int a = 0; a < 3; ++a) trial.at(f, 4, a) = nan;
  return trial;
}

Trial simulate_trial(const Participant& participant, const TrialCondition& condition, RandomStream& rng,
                     const SimulationOptions& options) {
  const TrialPlan plan = plan_trial(participant, condition, rng, options.plan);
  if (options.tracker.point_set != PointSet::kMarkers)
    return render_tracker_trial(participant, condition, plan, options.tracker);
  return render_trial(participant, condition, plan, options.noise_m);
}

}  // namespace motion::sim
