// One simulated trial: plan it (trial_plan.h), evaluate the body model at
// every frame (body_kinematics.h), add marker noise and gaps.
#pragma once

#include "core/mocap/trial.h"
#include "core/random/random.h"
#include "core/sim/participant.h"
#include "core/sim/study_design.h"
#include "core/sim/trial_plan.h"

namespace motion::sim {

struct SimulationOptions {
  double rate_hz = 119.88;
  double noise_m = 0.001;                 // sd of the Gaussian noise on every coordinate
  double gap_trial_fraction = 0.35;       // share of trials with 1-3 short gaps (< 0.1 s each) anywhere
  double long_gap_trial_fraction = 0.05;  // share with a 0.2-0.5 s gap at a grasp or release
  double glitch_trial_fraction = 0.04;    // share with a marker swap or ghost sample
  CueSwitches cues;                       // which label effects are simulated (label_effects.h)
  double label_noise = 0.05;              // annotation.h
  double ambiguous_label_rate = 0.4;      // annotation.h
};

// The markers of a plan at frames t = f / rate (canonical order, metres), with
// Gaussian noise of sd noise_m from the plan's noise stream, the plan's
// marker swaps and ghost samples, NaN in the plan's gaps and, when
// condition.c7_missing, in the whole C7 column. Id, labels and marker names
// are set.
Trial render_trial(const Participant& participant, const TrialCondition& condition, const TrialPlan& plan,
                   double noise_m);

// The planning part of the options.
PlanOptions plan_options(const SimulationOptions& options);

// plan_trial + render_trial. The trial's randomness comes from `rng` only.
Trial simulate_trial(const Participant& participant, const TrialCondition& condition, RandomStream& rng,
                     const SimulationOptions& options = {});

}  // namespace motion::sim
