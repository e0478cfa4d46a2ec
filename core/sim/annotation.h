// How an annotator labels the strategy of a trial.
//
// The study's strategies were labelled by people watching the trials. Human
// annotation errs in two ways, and the simulator does both:
//  - at random, rarely: a share label_noise of the trials gets the label of
//    a neighbouring strategy (one grip different, strategy.h);
//  - where a trial is ambiguous, often: with probability
//    ambiguous_label_rate it is labelled as it looks rather than as it was
//    done. A trial is ambiguous when one hand's part in it is brief, under
//    35 % of the transport (lift-off to placing):
//      a steadying touch in a one-handed carry (A, B)    looks bimanual (G)
//      a bimanual carry whose helping hand held briefly  looks one-handed (A, B)
//      a hand-off late into the carry or just after lift looks one-handed:
//                                                        the hand that held longer
// The condition keeps the strategy performed; the trial's labels carry the
// annotated one.
#pragma once

#include "core/random/random.h"
#include "core/sim/participant.h"
#include "core/sim/strategy.h"
#include "core/sim/trial_plan.h"

namespace motion::sim {

// The strategy a trial looks like when a brief hand part is missed or
// counted, or `performed` when no part is brief.
Strategy apparent_strategy(const TrialPlan& plan, Strategy performed);

// The annotated strategy of a planned trial (always three draws from `rng`).
Strategy annotate_strategy(const TrialPlan& plan, Strategy performed, const PlanOptions& options, RandomStream& rng);

}  // namespace motion::sim
