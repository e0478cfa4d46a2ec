// Helpers shared by the export tests (header only): a simulated study trial
// with its fitted skeleton, and a joint of the skeleton by name.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "core/mocap/skeleton.h"
#include "core/mocap/trial.h"
#include "core/sim/corpus.h"

namespace motion::test {

// Trial `index` of a small simulated corpus (two participants, every marker present).
inline Trial simulated_study_trial(std::size_t index = 0) {
  sim::SimulatorConfig config;
  config.participants = 2;
  config.trial_limit = index + 1;
  config.threads = 1;
  config.missing_c7_trials = 0;
  const sim::CorpusPlan plan = sim::plan_corpus(config);
  return sim::simulate_corpus_trial(plan, index % plan.trials.size());
}

inline Eigen::Vector3d skeleton_joint(const Skeleton& s, int64_t frame, Joint j) {
  return s.joints[static_cast<std::size_t>(frame)][static_cast<std::size_t>(static_cast<int>(j))];
}

}  // namespace motion::test
