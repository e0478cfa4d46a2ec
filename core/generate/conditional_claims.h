// The study's claims about what the condition does to a generated motion
// (report 6.3.1), measured on generated and real motions alike:
//   - strategy: "for a light unbalanced object, movement tends to use a
//     uni-manual strategy"; "for a heavy balanced object ... more careful
//     bimanual transport strategies". Each motion's strategy is read by a
//     trained strategy classifier (the same one for both sets), and per
//     condition cell the shares of the 9 strategies and of three groups are
//     compared: unimanual (A, B), hand-off (C, D) and bimanual at some point
//     (E, F, G, H, I), with the total variation distance between the
//     generated and the real 9-way mix;
//   - posture: "the figure tends to be more stooped" with a heavy object. A
//     motion's trunk flexion is the mean over its frames of the angle between
//     the vertical and the line from the hip centre (mean of the 4 waist
//     markers) to C7, in degrees; compared per weight.
// Both sets are 32-frame motions over their carry (the synthesis sampling,
// sampling.h). The strategy classifier reads a recording, so each motion
// becomes one (carry_recording): resampled at 119.88 Hz over its duration
// with 1.5 s of still hold before and after, as a carry between two rests
// is recorded. The classifier's accuracy on the real set so rebuilt is
// reported too: it says how much the rebuilding costs.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/classify/classifier_model.h"
#include "core/generate/generator_model.h"
#include "core/generate/wgan_trainer.h"

namespace motion {

// A 32-frame motion over duration_s as a recording: rate_hz, still_s held at
// both ends. Throws std::invalid_argument for fewer than 2 frames or a duration
// or rate that is not positive.
Trial carry_recording(const Trial& motion, double duration_s, double rate_hz = 119.88, double still_s = 1.5);

// Mean trunk flexion over the frames (degrees from the vertical); NaN when no
// frame has C7 and the four waist markers.
double trunk_flexion_deg(const Trial& motion);

struct StrategyMix {
  int64_t motions = 0;                         // classified
  int64_t unreadable = 0;                      // the classifier's preprocessing refused them (no bowl motion, ...)
  std::map<std::string, double> shares;        // strategy letter -> share of the classified
  std::map<std::string, double> group_shares;  // unimanual, hand-off, bimanual
};

struct CellClaims {
  std::string cell;  // "heavy/balanced"
  StrategyMix generated, real;
  double strategy_tv_distance = 0;  // 1/2 sum |generated - real| over the 9 strategies
};

struct FlexionStats {
  int64_t n = 0;
  double mean_deg = 0, sd_deg = 0;
};

struct ConditionalClaims {
  std::vector<CellClaims> cells;                          // schema cell order
  std::map<std::string, FlexionStats> generated_flexion;  // weight -> stats
  std::map<std::string, FlexionStats> real_flexion;
  double real_strategy_accuracy = 0;  // the classifier on the rebuilt real motions against their labels
};

// Needs a schema with a "weight" field for the flexion rows (cells without
// one still get the strategy rows). `generated` carry their labels; `real`
// are the comparison motions with their true labels.
ConditionalClaims measure_conditional_claims(const ConditionSchema& schema,
                                             const std::vector<GeneratedMotion>& generated,
                                             const std::vector<const SynthesisTrial*>& real,
                                             const ClassifierModel& strategy_classifier);

}  // namespace motion
