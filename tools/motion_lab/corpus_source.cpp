#include "tools/motion_lab/corpus_source.h"

#include "core/mocap/dataset.h"
#include "core/sim/corpus.h"
#include "tools/motion_lab/progress_bar.h"

namespace motion::lab {

void CorpusSource::add_options(CLI::App& cmd) {
  cmd.add_option("--data", data_dir, "dataset folder (manifest.csv + trial files); default: the simulated corpus")
      ->check(CLI::ExistingDirectory);
  cmd.add_option("--corpus-seed", corpus_seed, "seed of the simulated corpus (without --data)")->capture_default_str();
  cmd.add_option("--participants", participants, "participants of the simulated corpus")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
}

std::string CorpusSource::describe() const {
  if (!data_dir.empty()) return "dataset " + data_dir;
  return "simulated corpus seed " + std::to_string(corpus_seed) + " (" + std::to_string(participants) +
         " participants)";
}

std::vector<Trial> CorpusSource::load() const {
  std::vector<Trial> trials;
  if (!data_dir.empty()) {
    const Dataset dataset = Dataset::open(data_dir);
    ProgressBar bar("load " + data_dir);
    trials = dataset.load_all([&bar](std::size_t done, std::size_t total) { bar.update(done, total); });
    bar.finish();
    return trials;
  }
  sim::SimulatorConfig config;
  config.seed = corpus_seed;
  config.participants = participants;
  ProgressBar bar("simulate corpus");
  for (auto& s :
       sim::simulate_corpus(config, [&bar](std::size_t done, std::size_t total) { bar.update(done, total); })) {
    trials.push_back(std::move(s.trial));
  }
  bar.finish();
  return trials;
}

}  // namespace motion::lab
