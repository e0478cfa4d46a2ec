// The simulated study corpus: 13 participants x 22 conditions x 3 start
// orientations = 858 trials at 119.88 Hz (report chapter 4.1), with all
// labels, the C7 marker missing entirely in 53 of them (chosen from the seed)
// and the strategy counts of Table 4.1 over the 805 others.
//
//   SimulatorConfig config;                         // the study's design
//   write_corpus("/data/sim", config, [](std::size_t done, std::size_t total) { ... });
//
// writes one Vicon CSV per trial (millimetres, subject = participant id,
// e.g. P01_S_heavy_balanced_facing.csv; trials without C7 are written too,
// with an empty C7 column) and manifest.csv (dataset.h). The same seed gives
// a byte-identical folder whatever the thread count; another seed gives other
// participants and other trials.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/mocap/trial.h"
#include "core/sim/participant.h"
#include "core/sim/strategy_model.h"
#include "core/sim/study_design.h"
#include "core/sim/trial_simulator.h"

namespace motion::sim {

// The named corpora. "default" is the project's training corpus.
// "validation-2" (also "test", its earlier name) has its own seed and so 13
// other participants: a second validation corpus (it was the test corpus, and
// its figures were read too often to test anything). "sealed" is the test
// corpus: its own seed, 13 more participants, varied scenes, evaluated only
// by scripts/release-eval.sh (once per shipped model, after every choice);
// plan_corpus refuses its seed unless the environment variable
// MOTION_RELEASE_EVAL is 1, which only that script sets.
inline constexpr uint64_t kDefaultCorpusSeed = 20190901;
inline constexpr uint64_t kTestCorpusSeed = 27182818;
inline constexpr uint64_t kSealedTestCorpusSeed = 16180339;
// The seed of a named corpus; throws std::invalid_argument naming the known ones.
uint64_t named_corpus_seed(const std::string& name);

struct SimulatorConfig {
  uint64_t seed = kDefaultCorpusSeed;
  int participants = 13;
  double rate_hz = 119.88;
  double noise_m = 0.001;                 // Gaussian marker noise (sd per coordinate)
  double gap_trial_fraction = 0.35;       // share of trials with a few short gaps anywhere
  double long_gap_trial_fraction = 0.05;  // share with a 0.2-0.5 s gap at a grasp or release
  double glitch_trial_fraction = 0.04;    // share with a marker swap or ghost sample
  double label_noise = 0.05;              // share of strategy labels annotated as a random neighbouring strategy
  double ambiguous_label_rate = 0.4;  // chance an ambiguous trial's strategy is annotated as it looks (annotation.h)
  CueSwitches cues;                   // which label effects are simulated (label_effects.h)
  int missing_c7_trials = -1;         // -1: the study's 53 of 858, scaled to the corpus size
  bool match_study_strategy_counts = true;  // see assign_strategies in strategy_model.h
  StrategyModel strategy_model = default_strategy_model();
  std::size_t trial_limit = 0;  // 0: every trial; else only the first ones of the design (previews, tests)
  int threads = 0;              // 0: motion::num_threads()
  int csv_decimals = 3;         // digits after the decimal point, in millimetres
  SceneOptions scenes;          // the study's layout (default) or varied scenes (scene_layout.h)
  TrackerOptions tracker;       // markers (default) or a body tracker's joints (tracker_trial.h)
};

// Throws std::invalid_argument for the sealed corpus's seed unless
// MOTION_RELEASE_EVAL=1, and for it with the study's scenes.
void check_sealed_corpus(const SimulatorConfig& config);

// Everything about the corpus except the marker positions (cheap).
struct CorpusPlan {
  SimulatorConfig config;
  std::vector<Participant> participants;
  std::vector<TrialCondition> trials;   // design order, with strategy, c7_missing and seed set
  StrategyAssignmentResult strategies;  // the strategies performed
  // The annotated strategies' counts over the trials with C7 (annotation.h):
  // with match_study_strategy_counts these are the ones near the study's.
  std::array<int, kStrategyCount> annotated_counts{};

  const Participant& participant_of(const TrialCondition& c) const {
    return participants.at(static_cast<std::size_t>(c.participant));
  }
  std::string trial_id(std::size_t i) const { return trial_stem(participant_of(trials.at(i)).id, trials.at(i)); }
};

CorpusPlan plan_corpus(const SimulatorConfig& config);

// What simulate_trial is given for the trials of this configuration.
SimulationOptions simulation_options(const SimulatorConfig& config);

// The annotated strategies' counts of a plan over its trials with C7 (each trial planned once).
std::array<int, kStrategyCount> annotated_strategy_counts(const CorpusPlan& plan);

// Trial i of a plan (deterministic: its own random stream).
Trial simulate_corpus_trial(const CorpusPlan& plan, std::size_t i);

struct SimulatedTrial {
  TrialCondition condition;
  Trial trial;
};

// done / total, after each trial; called from worker threads, one call at a time.
using CorpusProgress = std::function<void(std::size_t done, std::size_t total)>;

// All trials in memory (about 0.3 GB for the full corpus), or the first
// config.trial_limit of them.
std::vector<SimulatedTrial> simulate_corpus(const SimulatorConfig& config, const CorpusProgress& progress = {});

// The plan of trial i (its scene, timeline and recording faults), as
// simulate_corpus_trial draws it.
TrialPlan plan_corpus_trial(const CorpusPlan& plan, std::size_t i);

// Creates `dir` if needed and writes the trial files and manifest.csv (of
// the first config.trial_limit trials when set). With varied scenes also
// scenes.csv, one row per trial (lab coordinates of the bowl spots' centres,
// metres; the end spot relative to the start one in the participant's frame
// at the start: x towards the start spot as seen from the pivot, y to the left):
//   trial_id,bowl_start_x_m,bowl_start_y_m,bowl_end_x_m,bowl_end_y_m,end_forward_m,end_left_m,
//   start_table_height_m,end_table_height_m,walk_m
void write_corpus(const std::string& dir, const SimulatorConfig& config, const CorpusProgress& progress = {});

}  // namespace motion::sim
