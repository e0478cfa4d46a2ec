// The study's design (report chapter 4.1): 4 bowl sizes x 3 weights - 1 (the
// XL bowl has no "heavy" condition: empty it already weighs more than 640 g)
// = 11 objects, x 2 balance conditions = 22 conditions, each from 3 start
// orientations, for every participant: 66 trials each, 858 for 13 people.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/mocap/trial.h"
#include "core/sim/strategy.h"

namespace motion::sim {

// The participant's start orientation relative to the bowl on the first table.
//   facing: facing the bowl
//   left:   facing to the left of it (the bowl is on the participant's right)
//   right:  facing to the right of it (the bowl is on the participant's left,
//           and the participant already faces part of the way towards the
//           second table, which is to the right)
enum class Orientation { kFacing = 0, kLeft, kRight };

struct TrialCondition {
  int participant = 0;  // index into the corpus' participants
  int size = 0;         // index into size_labels(): S M L XL
  int weight = 0;       // index into weight_labels(): heavy heavier heaviest
  bool balanced = false;
  Orientation orientation = Orientation::kFacing;
  Strategy strategy = Strategy::kG;  // the strategy performed
  bool c7_missing = false;           // the C7 marker is absent for the whole trial
  uint64_t seed = 0;                 // the trial's own random stream

  const std::string& size_label() const;
  const std::string& weight_label() const;
  const std::string& balance_label() const;
  const std::string& orientation_label() const;
  double weight_kg() const;
  double bowl_diameter_m() const;
  double bowl_height_m() const;
  // Labels with the given participant id.
  TrialLabels labels(const std::string& participant_id) const;
};

// "P01_S_heavy_balanced_facing": trial id and file stem.
std::string trial_stem(const std::string& participant_id, const TrialCondition& c);

// The 66 (participant, condition, orientation) cells of one participant, in
// the order size, weight, balance (balanced first), orientation. Strategy,
// C7 and seed are left at their defaults.
std::vector<TrialCondition> participant_design(int participant);
// participant_design(0) ... participant_design(participants - 1), concatenated.
std::vector<TrialCondition> study_design(int participants);

inline constexpr int kConditionsPerParticipant = 22;
inline constexpr int kTrialsPerParticipant = 66;

}  // namespace motion::sim
