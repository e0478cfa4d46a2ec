#include "core/sim/strategy_model.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/random/random.h"

namespace motion::sim {
namespace {

constexpr uint64_t kStrategyStream = 0x5354524154ull;  // "STRAT"

double side_of(Orientation o, bool left_hand) {
  switch (o) {
    case Orientation::kFacing:
      return 0.0;
    case Orientation::kLeft:  // facing left of the bowl: it is on the right
      return left_hand ? -1.0 : 1.0;
    case Orientation::kRight:
      break;
  }
  return left_hand ? 1.0 : -1.0;
}

double bimanual_share(Strategy s) {
  switch (s) {
    case Strategy::kG:
      return 1.0;
    case Strategy::kE:
    case Strategy::kF:
    case Strategy::kH:
    case Strategy::kI:
      return 0.5;
    default:
      return 0.0;
  }
}

StrategyVector softmax(const StrategyVector& u) {
  double m = -std::numeric_limits<double>::infinity();
  for (double v : u) m = std::max(m, v);
  StrategyVector p{};
  double sum = 0;
  for (std::size_t i = 0; i < u.size(); ++i) sum += (p[i] = std::exp(u[i] - m));
  for (double& v : p) v /= sum;
  return p;
}

StrategyVector scaled_targets(std::size_t usable) {
  StrategyVector t{};
  const double scale = static_cast<double>(usable) / 805.0;
  for (int s = 0; s < kStrategyCount; ++s)
    t[static_cast<std::size_t>(s)] = scale * study_strategy_counts()[static_cast<std::size_t>(s)];
  return t;
}

}  // namespace

StrategyModel default_strategy_model() {
  StrategyModel m;
  // Tuned with calibrate_intercepts over 2,000 simulated participants (seed
  // 1, the study's design) so that the expected shares are those of Table 4.1.
  m.intercept = {-1.351, -2.325, -1.957, -2.409, -1.890, -3.095, 0.000, -3.803, -3.345};
  return m;
}

const std::array<int, kStrategyCount>& study_strategy_counts() {
  static const std::array<int, kStrategyCount> counts = {40, 227, 94, 44, 31, 34, 318, 13, 4};
  return counts;
}

StrategyVector strategy_utilities(const StrategyModel& model, const Participant& participant,
                                  const TrialCondition& condition) {
  const double size_z = (condition.bowl_diameter_m() - 0.24) / 0.1;
  const double weight_z = condition.weight_kg() - 1.14;
  const double balance_z = condition.balanced ? 0.5 : -0.5;
  const bool left_dominant = participant.dominant_hand == Hand::kLeft;
  auto dominant = [&](bool left_hand) { return left_hand == left_dominant ? 0.5 : -0.5; };
  auto target = [](bool left_hand) { return left_hand ? -0.5 : 0.5; };

  StrategyVector u{};
  for (Strategy s : all_strategies()) {
    const auto i = static_cast<std::size_t>(s);
    const GripPlan g = grip_plan(s);
    double v = model.intercept[i];
    v += bimanual_share(s) * (model.size_bimanual * size_z + model.weight_bimanual * weight_z +
                              model.balance_bimanual * balance_z + participant.preference.bimanual);
    if (s == Strategy::kC || s == Strategy::kD) v += model.balance_handoff * balance_z + participant.preference.handoff;
    if (!g.first.bimanual()) {
      const bool left = g.first.left;
      v += model.bowl_side_first * side_of(condition.orientation, left) +
           (model.dominant_first + participant.preference.dominance) * dominant(left);
    }
    if (!g.second.bimanual()) {
      const bool left = g.second.left;
      v += model.target_side_second * target(left) + model.dominant_second * dominant(left);
    }
    u[i] = v;
  }
  return u;
}

StrategyVector strategy_probabilities(const StrategyModel& model, const Participant& participant,
                                      const TrialCondition& condition) {
  return softmax(strategy_utilities(model, participant, condition));
}

StrategyVector expected_strategy_counts(const StrategyModel& model, const std::vector<Participant>& participants,
                                        const std::vector<TrialCondition>& trials, bool include_missing_c7) {
  StrategyVector e{};
  for (const TrialCondition& c : trials) {
    if (c.c7_missing && !include_missing_c7) continue;
    const StrategyVector p = strategy_probabilities(model, participants.at(static_cast<std::size_t>(c.participant)), c);
    for (std::size_t i = 0; i < e.size(); ++i) e[i] += p[i];
  }
  return e;
}

double calibrate_intercepts(StrategyModel& model, const std::vector<Participant>& participants,
                            const std::vector<TrialCondition>& trials, const StrategyVector& targets, int iterations) {
  double worst = 0;
  for (int it = 0; it <= iterations; ++it) {
    const StrategyVector e = expected_strategy_counts(model, participants, trials);
    worst = 0;
    for (std::size_t i = 0; i < e.size(); ++i) {
      if (!(targets[i] > 0)) continue;
      worst = std::max(worst, std::abs(e[i] - targets[i]) / targets[i]);
      if (it < iterations && e[i] > 0) model.intercept[i] += std::log(targets[i] / e[i]);
    }
    if (worst < 1e-9) break;
  }
  // Softmax is shift-invariant: anchor G at 0 so intercepts stay comparable.
  const double g = model.intercept[static_cast<std::size_t>(Strategy::kG)];
  for (double& v : model.intercept) v -= g;
  return worst;
}

StrategyAssignmentResult assign_strategies(std::vector<TrialCondition>& trials,
                                           const std::vector<Participant>& participants, uint64_t seed,
                                           const StrategyModel& model, const StrategyAssignment& options) {
  StrategyAssignmentResult result;
  result.model = model;
  std::size_t usable = 0;
  for (const TrialCondition& c : trials) usable += c.c7_missing ? 0 : 1;
  result.targets = options.targets.value_or(scaled_targets(usable));
  if (options.calibrate && usable > 0) calibrate_intercepts(result.model, participants, trials, result.targets);

  std::vector<StrategyVector> probabilities;
  probabilities.reserve(trials.size());
  for (const TrialCondition& c : trials)
    probabilities.push_back(
        strategy_probabilities(result.model, participants.at(static_cast<std::size_t>(c.participant)), c));

  auto evaluate = [&](const std::vector<Strategy>& draw, std::array<int, kStrategyCount>& counts) {
    counts.fill(0);
    for (std::size_t i = 0; i < trials.size(); ++i)
      if (!trials[i].c7_missing) ++counts[static_cast<std::size_t>(draw[i])];
    double worst = 0;
    for (std::size_t s = 0; s < counts.size(); ++s) {
      if (result.targets[s] < options.min_count) continue;
      worst = std::max(worst, std::abs(counts[s] - result.targets[s]) / result.targets[s]);
    }
    return worst;
  };

  std::vector<Strategy> draw(trials.size()), best;
  std::array<int, kStrategyCount> counts{}, best_counts{};
  double best_error = std::numeric_limits<double>::infinity();
  const int attempts = options.match_counts ? std::max(1, options.max_attempts) : 1;
  for (int attempt = 0; attempt < attempts; ++attempt) {
    RandomStream rng(derive_stream_seed(seed, kStrategyStream, static_cast<uint64_t>(attempt)));
    for (std::size_t i = 0; i < trials.size(); ++i) {
      // Inverse CDF of the trial's probabilities (they sum to 1).
      const StrategyVector& p = probabilities[i];
      const double u = rng.uniform();
      std::size_t k = 0;
      double acc = p[0];
      while (k + 1 < p.size() && u >= acc) acc += p[++k];
      draw[i] = static_cast<Strategy>(k);
    }
    const double error = evaluate(draw, counts);
    result.attempts = attempt + 1;
    if (error < best_error) {
      best_error = error;
      best = draw;
      best_counts = counts;
    }
    if (!options.match_counts || error <= options.tolerance) break;
  }
  for (std::size_t i = 0; i < trials.size(); ++i) trials[i].strategy = best[i];
  result.counts = best_counts;
  result.max_relative_error = best_error;
  return result;
}

}  // namespace motion::sim
