#include "tools/motion_lab/corpus_source.h"

#include "core/mocap/dataset/dataset.h"
#include "core/mocap/naming/point_sets.h"
#include "core/sim/corpus.h"
#include "tools/motion_lab/progress_bar.h"
#include "tools/motion_lab/simulator_options.h"

namespace motion::lab {

void CorpusSource::add_options(CLI::App& cmd) {
  cmd.add_option("--data", data_dir, "dataset folder (manifest.csv + trial files); default: the simulated corpus")
      ->check(CLI::ExistingDirectory);
  add_simulator_options(cmd, simulation, "--corpus-seed");
}

std::string CorpusSource::describe() const {
  if (!data_dir.empty()) return "dataset " + data_dir;
  return "simulated corpus " + describe_simulation(simulation);
}

namespace {

// A tracker's trials as the canonical 16 virtual markers (point_sets.h), so the models read them as markers.
void to_virtual_markers(std::vector<Trial>& trials, PointSet set) {
  if (set == PointSet::kMarkers) return;
  for (Trial& t : trials) t = canonical_from_joints(t, set);
}

}  // namespace

std::vector<Trial> CorpusSource::load() const {
  std::vector<Trial> trials;
  if (!data_dir.empty()) {
    const Dataset dataset = Dataset::open(data_dir);
    ProgressBar bar("load " + data_dir);
    trials = dataset.load_all([&bar](std::size_t done, std::size_t total) { bar.update(done, total); });
    bar.finish();
  } else {
    ProgressBar bar("simulate corpus");
    for (auto& s :
         sim::simulate_corpus(simulation, [&bar](std::size_t done, std::size_t total) { bar.update(done, total); })) {
      trials.push_back(std::move(s.trial));
    }
    bar.finish();
  }
  to_virtual_markers(trials, simulation.tracker.point_set);
  return trials;
}

}  // namespace motion::lab
