#include "core/generate/conditional_claims.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "core/eval/classification_metrics.h"
#include "core/mocap/naming/label_vocabulary.h"
#include "core/mocap/preprocessing/gap_filling.h"
#include "core/mocap/preprocessing/motion_window.h"
#include "core/mocap/preprocessing/sampling.h"

namespace motion {

Trial carry_recording(const Trial& motion, double duration_s, double rate_hz, double still_s) {
  if (!(duration_s > 0) || !std::isfinite(duration_s) || !(rate_hz > 0) || !(still_s >= 0) || motion.frames < 2) {
    throw std::invalid_argument("carry_recording: need a motion of 2 frames or more, a positive duration and rate");
  }
  const double span = duration_s + 2 * still_s;
  const auto frames = static_cast<int64_t>(std::floor(span * rate_hz)) + 1;
  // The motion's own time runs from 0 to duration_s at rate (frames - 1) / duration_s.
  std::vector<double> times(static_cast<std::size_t>(frames));
  for (int64_t f = 0; f < frames; ++f) times[static_cast<std::size_t>(f)] = static_cast<double>(f) / rate_hz - still_s;
  Trial source = motion;
  source.frame_rate_hz = static_cast<double>(motion.frames - 1) / duration_s;
  Trial out = sample_at_times(source, times, rate_hz);
  out.id = motion.id;
  out.labels = motion.labels;
  return out;
}

double trunk_flexion_deg(const Trial& motion) {
  const int64_t c7 = motion.required_marker_index("C7");
  const int64_t waist[4] = {motion.required_marker_index("LASI"), motion.required_marker_index("RASI"),
                            motion.required_marker_index("LPSI"), motion.required_marker_index("RPSI")};
  double sum = 0;
  int64_t n = 0;
  for (int64_t f = 0; f < motion.frames; ++f) {
    double hip[3] = {0, 0, 0};
    for (int64_t m : waist)
      for (int a = 0; a < 3; ++a) hip[a] += motion.at(f, m, a) / 4;
    const double dx = motion.at(f, c7, 0) - hip[0], dy = motion.at(f, c7, 1) - hip[1],
                 dz = motion.at(f, c7, 2) - hip[2];
    const double length = std::sqrt(dx * dx + dy * dy + dz * dz);
    if (!std::isfinite(length) || length <= 0) continue;
    sum += std::acos(std::clamp(dz / length, -1.0, 1.0)) * 180 / std::numbers::pi;
    ++n;
  }
  return n == 0 ? std::nan("") : sum / static_cast<double>(n);
}

namespace {

// The classifier's strategy of each motion, per cell.
struct CellReadings {
  std::vector<std::string> generated, real;
  int64_t generated_unreadable = 0, real_unreadable = 0;
};

StrategyMix mix_of(const std::vector<std::string>& strategies, int64_t unreadable) {
  StrategyMix mix;
  mix.motions = static_cast<int64_t>(strategies.size());
  mix.unreadable = unreadable;
  for (const std::string& s : strategy_labels()) mix.shares[s] = 0;
  for (const char* g : {"unimanual", "hand-off", "bimanual"}) mix.group_shares[g] = 0;
  if (strategies.empty()) return mix;
  const double w = 1.0 / static_cast<double>(strategies.size());
  for (const std::string& s : strategies) {
    mix.shares[s] += w;
    mix.group_shares[strategy_group(s)] += w;
  }
  return mix;
}

// Over the finite values (a motion without the trunk markers has NaN flexion).
FlexionStats stats_of(const std::vector<double>& values) {
  std::vector<double> finite;
  for (double v : values)
    if (std::isfinite(v)) finite.push_back(v);
  const MeanAndSpread m = mean_and_spread(finite);
  return {static_cast<int64_t>(finite.size()), m.mean, m.stddev};
}

// The strategy the classifier reads in a motion, or "" when its preprocessing refuses it.
std::string read_strategy(const ClassifierModel& classifier, const Trial& motion, double duration_s) {
  try {
    return classifier.classify_trial(carry_recording(motion, duration_s)).label;
  } catch (const RejectedTrial&) {
    return "";
  } catch (const NoMotionError&) {
    return "";
  } catch (const std::invalid_argument&) {
    return "";
  }
}

}  // namespace

ConditionalClaims measure_conditional_claims(const ConditionSchema& schema,
                                             const std::vector<GeneratedMotion>& generated,
                                             const std::vector<const SynthesisTrial*>& real,
                                             const ClassifierModel& strategy_classifier) {
  if (strategy_classifier.task() != Task::kStrategy) {
    throw std::invalid_argument("conditional claims: the classifier reads " + to_string(strategy_classifier.task()) +
                                ", not strategy");
  }
  std::vector<CellReadings> cells(static_cast<std::size_t>(schema.cell_count()));
  std::map<std::string, std::vector<double>> generated_flexion, real_flexion;
  for (const GeneratedMotion& g : generated) {
    CellReadings& c = cells[static_cast<std::size_t>(schema.cell_index(g.labels))];
    const std::string s = read_strategy(strategy_classifier, g.trial, g.duration_s);
    if (s.empty()) {
      ++c.generated_unreadable;
    } else {
      c.generated.push_back(s);
    }
    if (g.labels.count("weight")) generated_flexion[g.labels.at("weight")].push_back(trunk_flexion_deg(g.trial));
  }
  int64_t right = 0, read = 0;
  for (const SynthesisTrial* t : real) {
    const Trial motion =
        from_feature_matrix(t->features, static_cast<double>(t->features.rows() - 1) / t->duration_s, t->id);
    CellReadings& c = cells[static_cast<std::size_t>(schema.cell_index(schema.labels_of(t->labels)))];
    const std::string s = read_strategy(strategy_classifier, motion, t->duration_s);
    if (s.empty()) {
      ++c.real_unreadable;
    } else {
      c.real.push_back(s);
      ++read;
      right += s == t->labels.strategy;
    }
    real_flexion[t->labels.weight].push_back(trunk_flexion_deg(motion));
  }
  ConditionalClaims claims;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    CellClaims cell{schema.cell_name(static_cast<int64_t>(i)),
                    mix_of(cells[i].generated, cells[i].generated_unreadable),
                    mix_of(cells[i].real, cells[i].real_unreadable)};
    for (const std::string& s : strategy_labels())
      cell.strategy_tv_distance += 0.5 * std::abs(cell.generated.shares[s] - cell.real.shares[s]);
    claims.cells.push_back(std::move(cell));
  }
  for (const auto& [w, v] : generated_flexion) claims.generated_flexion[w] = stats_of(v);
  for (const auto& [w, v] : real_flexion) claims.real_flexion[w] = stats_of(v);
  claims.real_strategy_accuracy = read == 0 ? std::nan("") : static_cast<double>(right) / static_cast<double>(read);
  return claims;
}

}  // namespace motion
