// One simulated trial: plan it (trial_plan.h), evaluate the body model at
// every frame (body_kinematics.h), add marker noise and gaps.
#pragma once

#include "core/mocap/trial.h"
#include "core/random/random.h"
#include "core/sim/participant.h"
#include "core/sim/study_design.h"
#include "core/sim/tracker_trial.h"
#include "core/sim/trial_plan.h"

namespace motion::sim {

struct SimulationOptions {
  PlanOptions plan;        // rate, recording faults, cues, annotation (trial_plan.h)
  double noise_m = 0.001;  // sd of the Gaussian noise on every coordinate
  TrackerOptions tracker;  // a tracker's point set instead of the markers (tracker_trial.h)
};

// The markers of a plan at frames t = f / rate (canonical order, metres), with
// Gaussian noise of sd noise_m from the plan's noise stream, the plan's
// marker swaps and ghost samples, NaN in the plan's gaps and, when
// condition.c7_missing, in the whole C7 column. Id, labels and marker names
// are set.
Trial render_trial(const Participant& participant, const TrialCondition& condition, const TrialPlan& plan,
                   double noise_m);

// plan_trial + render_trial (render_tracker_trial with a tracker's point set).
// The trial's randomness comes from `rng` only.
Trial simulate_trial(const Participant& participant, const TrialCondition& condition, RandomStream& rng,
                     const SimulationOptions& options = {});

}  // namespace motion::sim
