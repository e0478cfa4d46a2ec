#include "core/sim/label_effects.h"

#include <stdexcept>

#include "core/random/random.h"

namespace motion::sim {
namespace {

struct CueInfo {
  std::string name;
  std::string label;
  double person_sd;  // between-person spread of the expression
  double trial_sd;   // trial-to-trial spread around it
};

// A tenth of the people barely show a given effect (Normal(0, 0.3): about
// half of them reversed); the others Normal(1, person_sd).
constexpr double kNonResponderShare = 0.1;

const std::array<CueInfo, kCueCount>& cue_table() {
  static const std::array<CueInfo, kCueCount> table = {{
      {"weight-tempo", "weight", 0.3, 0.7},
      {"weight-load", "weight", 0.3, 0.7},
      {"weight-posture", "weight", 0.3, 0.7},
      {"balance-tempo", "balance", 0.3, 0.7},
      {"balance-lift", "balance", 0.3, 0.7},
      {"balance-tilt", "balance", 0.3, 0.7},
      {"balance-gaze", "balance", 0.3, 0.7},
      {"balance-steadying", "balance", 0.3, 0.7},
      {"strategy-posture", "strategy", 0.3, 0.7},
  }};
  return table;
}

}  // namespace

const std::string& cue_name(Cue cue) { return cue_table().at(static_cast<std::size_t>(cue)).name; }
const std::string& cue_label(Cue cue) { return cue_table().at(static_cast<std::size_t>(cue)).label; }

const std::array<Cue, kCueCount>& all_cues() {
  static const std::array<Cue, kCueCount> cues = {
      Cue::kWeightTempo, Cue::kWeightLoad,  Cue::kWeightPosture,    Cue::kBalanceTempo,    Cue::kBalanceLift,
      Cue::kBalanceTilt, Cue::kBalanceGaze, Cue::kBalanceSteadying, Cue::kStrategyPosture,
  };
  return cues;
}

Cue cue_from_name(const std::string& name) {
  std::string known;
  for (Cue c : all_cues()) {
    if (cue_name(c) == name) return c;
    known += (known.empty() ? "" : ", ") + cue_name(c);
  }
  throw std::invalid_argument("unknown cue '" + name + "' (known: " + known + ")");
}

std::string CueSwitches::disabled_names() const {
  std::string out;
  for (Cue c : all_cues())
    if (!enabled(c)) out += (out.empty() ? "" : ",") + cue_name(c);
  return out;
}

CueExpression draw_cue_expression(RandomStream& rng) {
  CueExpression e;
  for (std::size_t k = 0; k < e.scale.size(); ++k) {
    const bool responds = !rng.bernoulli(kNonResponderShare);
    const double z = rng.normal();
    e.scale[k] = responds ? 1.0 + cue_table()[k].person_sd * z : 0.3 * z;
  }
  return e;
}

TrialCues draw_trial_cues(const CueExpression& expression, const CueSwitches& switches, RandomStream& rng) {
  TrialCues t;
  for (std::size_t k = 0; k < t.size.size(); ++k) {
    const double noise = rng.normal(0.0, cue_table()[k].trial_sd);  // drawn even when off: same stream either way
    t.size[k] = switches.on[k] ? expression.scale[k] + noise : 0.0;
  }
  return t;
}

}  // namespace motion::sim
