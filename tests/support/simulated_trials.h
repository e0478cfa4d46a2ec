// A trial of the simulated study corpus for tests and test fixtures: every
// marker present (no trial with C7 missing), two participants' design.
#pragma once

#include <cstddef>

#include "core/mocap/trial.h"

namespace motion::test {

// Trial `index` (modulo the design's count) of a two-participant corpus.
Trial simulated_study_trial(std::size_t index = 0);

}  // namespace motion::test
