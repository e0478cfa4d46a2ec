// How the labels of a trial show in the motion, and how much that differs
// between people and between trials.
//
// Every label effect of trial_plan.cpp (the cues) is scaled by a personal
// expression drawn once per participant: Normal(1, 0.3) for nine people in
// ten, who show the effect as described there give or take a third, and
// Normal(0, 0.3) for the tenth, who barely shows it or (half of them) the
// other way round. Each trial then adds its own noise to that expression
// (Normal(0, 0.7)), so even one person's trials overlap: an effect varies
// more from trial to trial than from person to person, and a classifier
// cannot lean on knowing the person. People who watch a moving object do not all do
// the same thing (Nagengast et al. 2009, Hasson et al. 2012, cited in
// trial_plan.cpp, report large individual differences in how they trade
// speed for stability), and a classifier that learned one fixed shortcut per
// label would fail on new people.
//
// The cues, each with a name for the ablation (SimulatorConfig::cues, the
// `--without-cue` option of motion-lab) and the label it speaks for:
//   weight-tempo      weight    heavier objects are transported more slowly
//   weight-load       weight    longer contact-to-lift (grip and load force build-up)
//   weight-posture    weight    more trunk flexion, held closer, more lateral lean
//   balance-tempo     balance   the balanced bowl moves more slowly and more smoothly
//   balance-lift      balance   lower lift, longer placing and release
//   balance-tilt      balance   the balanced bowl is kept level
//   balance-gaze      balance   the eyes stay on the balanced bowl more often
//   balance-steadying balance   the free hand steadies a balanced bowl more often
//   strategy-posture  strategy  the trunk turns towards and leans away from a one-handed load
// Which hands hold the bowl when is the strategy itself, not a cue, and
// cannot be turned off.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace motion {
class RandomStream;
}

namespace motion::sim {

enum class Cue {
  kWeightTempo = 0,
  kWeightLoad,
  kWeightPosture,
  kBalanceTempo,
  kBalanceLift,
  kBalanceTilt,
  kBalanceGaze,
  kBalanceSteadying,
  kStrategyPosture,
};
inline constexpr int kCueCount = 9;

const std::string& cue_name(Cue cue);
const std::string& cue_label(Cue cue);       // the label it speaks for: "weight", "balance" or "strategy"
Cue cue_from_name(const std::string& name);  // throws std::invalid_argument listing the names
const std::array<Cue, kCueCount>& all_cues();

// Which cues the simulator produces (all by default).
struct CueSwitches {
  std::array<bool, kCueCount> on{true, true, true, true, true, true, true, true, true};
  bool enabled(Cue cue) const { return on[static_cast<std::size_t>(cue)]; }
  void disable(Cue cue) { on[static_cast<std::size_t>(cue)] = false; }
  // Comma-separated names of the disabled cues ("" when all are on).
  std::string disabled_names() const;
};

// A participant's personal expression of every cue (1 = the average person).
struct CueExpression {
  std::array<double, kCueCount> scale{1, 1, 1, 1, 1, 1, 1, 1, 1};
  double operator[](Cue cue) const { return scale[static_cast<std::size_t>(cue)]; }
};

// Draws a participant's expression: Normal(1, sd) per cue.
CueExpression draw_cue_expression(RandomStream& rng);

// One trial's size of every cue: expression + Normal(0, trial_sd), or 0 for a
// disabled cue.
struct TrialCues {
  std::array<double, kCueCount> size{};
  double operator[](Cue cue) const { return size[static_cast<std::size_t>(cue)]; }
};
TrialCues draw_trial_cues(const CueExpression& expression, const CueSwitches& switches, RandomStream& rng);

}  // namespace motion::sim
