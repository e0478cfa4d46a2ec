// Which strategy a participant uses for a trial: a multinomial logit over the
// nine strategies A-I with the trial's features and personal random effects.
//
// Utility of strategy s (logit units; the probabilities are a softmax):
//   U_s = intercept_s
//       + bimanual_s * (size_bimanual * (diameter - 0.24 m) / 0.1 m
//                       + weight_bimanual * (mass - 1.14 kg)
//                       + balance_bimanual * (balanced - 1/2) + preference.bimanual)
//       + handoff_s * (balance_handoff * (balanced - 1/2) + preference.handoff)
//       + [s lifts with one hand h]  bowl_side_first * side(h)
//                                    + (dominant_first + preference.dominance) * dominant(h)
//       + [s places with one hand h] target_side_second * target(h) + dominant_second * dominant(h)
// with bimanual_s = 1 for G, 1/2 for E F H I (bimanual for part of the carry),
// 0 otherwise; handoff_s = 1 for C and D; side(h) = +1 when the start
// orientation puts the bowl on h's side of the body, -1 on the other side, 0
// when facing it; dominant(h) = +1/2 for the dominant hand, -1/2 otherwise;
// target(h) = +1/2 for the right hand (the second table is to the right),
// -1/2 for the left.
//
// What the effects stand for:
//  - Larger objects make two-handed grips likelier: grip configurations change
//    from one to two hands at a fixed ratio of object to hand size
//    (body-scaled transitions, Cesari & Newell 2000, J Exp Psychol Hum Percept
//    Perform 26(5):1657-1668; Newell et al. 1989, Dev Psychobiol 22(1):1-13).
//    This is the strongest effect: 3.8 logits from S to XL.
//  - Heavier objects and the balance requirement favour bimanual grips too
//    (more force and more control of the object's tilt), but less strongly.
//  - Balancing discourages hand-offs, which perturb the bowl.
//  - Hand choice follows the object's hemispace: people reach with the hand on
//    the object's side, the non-dominant hand more often for objects on its
//    side (Bishop et al. 1996, Br J Psychol 87(2):269-285, the hand-preference
//    reaching task), on top of a preference for the dominant hand.
//  - The placing hand tends to be the one nearer the target and the dominant
//    one, which is what produces hand-offs from left to right (C) more often
//    than from right to left (D) in the study.
//
// The intercepts are tuned (calibrate_intercepts over a large population of
// simulated participants, see the test) so that the model's expected counts
// over the study's design reproduce Table 4.1 of the report. A corpus can in
// addition be matched to the table: assign_strategies recalibrates the
// intercepts to its own participants and draws the strategies conditioned on
// every count (of the strategies with >= 30 trials in the study) being within
// a tolerance of the table, by redrawing from new sub-streams until the
// condition holds.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/sim/participant.h"
#include "core/sim/strategy.h"
#include "core/sim/study_design.h"

namespace motion::sim {

using StrategyVector = std::array<double, kStrategyCount>;

struct StrategyModel {
  StrategyVector intercept{};
  double size_bimanual = 1.6;     // per 0.1 m of bowl diameter
  double weight_bimanual = 0.8;   // per kg
  double balance_bimanual = 0.9;  // balanced vs unbalanced
  double balance_handoff = -0.6;
  double bowl_side_first = 1.1;
  double dominant_first = 2.0;
  double dominant_second = 0.8;
  double target_side_second = 1.0;
};

// The tuned model.
StrategyModel default_strategy_model();

// Strategy counts of the study over its 805 usable trials (Table 4.1):
// A 40, B 227, C 94, D 44, E 31, F 34, G 318, H 13, I 4.
const std::array<int, kStrategyCount>& study_strategy_counts();

StrategyVector strategy_utilities(const StrategyModel& model, const Participant& participant,
                                  const TrialCondition& condition);
StrategyVector strategy_probabilities(const StrategyModel& model, const Participant& participant,
                                      const TrialCondition& condition);

// Sum of the probabilities over the trials (those with C7 unless include_missing_c7).
StrategyVector expected_strategy_counts(const StrategyModel& model, const std::vector<Participant>& participants,
                                        const std::vector<TrialCondition>& trials, bool include_missing_c7 = false);

// Adjusts the intercepts so the expected counts over the trials with C7 equal
// `targets` (fixed-point iteration intercept_s += log(target_s / expected_s);
// the intercept of a strategy with target 0 is left alone). Returns the
// largest remaining relative deviation.
double calibrate_intercepts(StrategyModel& model, const std::vector<Participant>& participants,
                            const std::vector<TrialCondition>& trials, const StrategyVector& targets,
                            int iterations = 300);

struct StrategyAssignment {
  bool calibrate = true;     // recalibrate the intercepts to these participants first
  bool match_counts = true;  // condition the draw on the counts being near the study's
  double tolerance = 0.10;   // relative, for strategies with scaled study count >= min_count
  double min_count = 30;
  int max_attempts = 20000;
  // Counts to match instead of the study's scaled to the trials (corpus.cpp
  // corrects them for what annotation changes).
  std::optional<StrategyVector> targets;
};

struct StrategyAssignmentResult {
  std::array<int, kStrategyCount> counts{};  // over the trials with C7
  StrategyVector targets{};                  // the study's counts scaled to these trials
  int attempts = 0;                          // draws until the condition held (1 when not matching)
  double max_relative_error = 0;             // over the strategies with target >= min_count
  StrategyModel model;                       // the (calibrated) model used
};

// Sets trials[i].strategy for every trial (those without C7 too, which are
// not counted). Deterministic for a seed.
StrategyAssignmentResult assign_strategies(std::vector<TrialCondition>& trials,
                                           const std::vector<Participant>& participants, uint64_t seed,
                                           const StrategyModel& model = default_strategy_model(),
                                           const StrategyAssignment& options = {});

}  // namespace motion::sim
