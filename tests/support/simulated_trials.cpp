#include "tests/support/simulated_trials.h"

#include "core/sim/corpus.h"

namespace motion::test {

Trial simulated_study_trial(std::size_t index) {
  sim::SimulatorConfig config;
  config.participants = 2;
  config.trial_limit = index + 1;
  config.threads = 1;
  config.missing_c7_trials = 0;
  const sim::CorpusPlan plan = sim::plan_corpus(config);
  return sim::simulate_corpus_trial(plan, index % plan.trials.size());
}

}  // namespace motion::test
