// What a capture system does to a trial: occlusion gaps and labelling
// faults, drawn into the plan (trial_simulator.cpp applies them to the
// rendered markers).
//
//  - Occlusion gaps cluster where real ones do: on the hands and the bowl
//    around grasp and release, when the hand covers the bowl's marker and the
//    body turns the hand away from the cameras: at each grasp and release
//    with probability grasp_gap_rate. Most are short (2-15 frames); in
//    long_gap_trial_fraction of the trials one of them lasts 0.2-0.5 s,
//    longer than the data layer fills (gap_filling.h, 0.2 s), so some trials
//    need long fills and a few are rejected, as real trials are. In
//    gap_trial_fraction of the trials 1-3 short gaps (< 0.1 s) fall on any
//    marker at any time.
//  - Labelling faults, in glitch_trial_fraction of the trials: two markers
//    of a left/right pair exchanged for 1-6 frames, or a ghost sample, a
//    marker displaced by 8-30 cm for 1-3 frames. The data layer finds both
//    as spikes and removes them (sample_spikes.h).
#pragma once

#include "core/random/random.h"
#include "core/sim/trial_plan.h"

namespace motion::sim {

// Fills plan.gaps, plan.glitches and plan.noise_seed from the plan's
// timeline (reach, contact, release of each hand); C7 gets no gap when it is
// missing anyway.
void plan_recording_faults(TrialPlan& plan, bool c7_missing, const PlanOptions& options, RandomStream& rng);

}  // namespace motion::sim
