// Where a command's trials come from: a dataset folder (--data DIR, real or
// simulated captures with a manifest) or the built-in simulated corpus
// generated in memory (--corpus NAME or --corpus-seed N, simulator_options.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/mocap/trial.h"
#include "core/sim/corpus.h"

namespace motion::lab {

struct CorpusSource {
  std::string data_dir;             // empty: simulate
  sim::SimulatorConfig simulation;  // without --data

  void add_options(CLI::App& cmd);
  std::string describe() const;     // "dataset DIR" or "simulated corpus seed N (13 participants)"
  std::vector<Trial> load() const;  // with a progress bar
};

}  // namespace motion::lab
