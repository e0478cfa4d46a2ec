#include "core/sim/study_design.h"

#include "core/mocap/naming/label_vocabulary.h"

namespace motion::sim {

const std::string& TrialCondition::size_label() const { return size_labels().at(static_cast<std::size_t>(size)); }
const std::string& TrialCondition::weight_label() const { return weight_labels().at(static_cast<std::size_t>(weight)); }
const std::string& TrialCondition::balance_label() const { return balance_labels()[balanced ? 0 : 1]; }
const std::string& TrialCondition::orientation_label() const {
  return orientation_labels().at(static_cast<std::size_t>(orientation));
}
double TrialCondition::weight_kg() const { return motion::weight_kg(weight_label()); }
double TrialCondition::bowl_diameter_m() const { return bowl_size(size_label()).diameter_m; }
double TrialCondition::bowl_height_m() const { return bowl_size(size_label()).height_m; }

TrialLabels TrialCondition::labels(const std::string& participant_id) const {
  TrialLabels l;
  l.participant = participant_id;
  l.size = size_label();
  l.weight = weight_label();
  l.balance = balance_label();
  l.orientation = orientation_label();
  l.strategy = strategy_label(strategy);
  return l;
}

std::string trial_stem(const std::string& participant_id, const TrialCondition& c) {
  return participant_id + "_" + c.size_label() + "_" + c.weight_label() + "_" + c.balance_label() + "_" +
         c.orientation_label();
}

std::vector<TrialCondition> participant_design(int participant) {
  std::vector<TrialCondition> out;
  out.reserve(kTrialsPerParticipant);
  for (int size = 0; size < 4; ++size) {
    for (int weight = 0; weight < 3; ++weight) {
      if (size == 3 && weight == 0) continue;  // no XL heavy
      for (int bal = 0; bal < 2; ++bal) {
        for (int o = 0; o < 3; ++o) {
          TrialCondition c;
          c.participant = participant;
          c.size = size;
          c.weight = weight;
          c.balanced = bal == 0;
          c.orientation = static_cast<Orientation>(o);
          out.push_back(c);
        }
      }
    }
  }
  return out;
}

std::vector<TrialCondition> study_design(int participants) {
  std::vector<TrialCondition> out;
  out.reserve(static_cast<std::size_t>(participants) * kTrialsPerParticipant);
  for (int p = 0; p < participants; ++p) {
    const auto d = participant_design(p);
    out.insert(out.end(), d.begin(), d.end());
  }
  return out;
}

}  // namespace motion::sim
