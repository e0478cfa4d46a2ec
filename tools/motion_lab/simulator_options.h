// The options every motion-lab command that simulates a corpus shares:
// which corpus (--corpus NAME or --corpus-seed N, --participants), which
// cues it shows (--without-cue, for the cue ablation) and its label noise.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "core/sim/corpus.h"

namespace motion::lab {

// Registers the options on `cmd`; they write into `config` when parsed.
// `seed_option` names the seed option ("--seed" for synth, "--corpus-seed" elsewhere).
void add_simulator_options(CLI::App& cmd, sim::SimulatorConfig& config, const std::string& seed_option);

// "seed N (13 participants)" plus the disabled cues and a changed label noise.
std::string describe_simulation(const sim::SimulatorConfig& config);

}  // namespace motion::lab
