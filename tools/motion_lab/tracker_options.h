// The options of a simulated body tracker (core/sim/tracker_trial.h) on every
// motion-lab command that simulates a corpus: --point-set and one --tracker-*
// option per effect, checked together once the command line is parsed.
#pragma once

#include <CLI/CLI.hpp>

#include "core/sim/tracker_trial.h"

namespace motion::lab {

// Registers the options on `cmd`; they write into `tracker` when parsed.
void add_tracker_options(CLI::App& cmd, sim::TrackerOptions& tracker);

}  // namespace motion::lab
