// Small real generator fixtures shared by the generator and server tests:
// six labelled synthetic carries (one per weight x balance cell) and a
// generator bundle with seeded, untrained networks whose normalisation and
// duration model are fitted on them, so its output is finite and in metres.
#pragma once

#include <cstdint>
#include <vector>

#include "core/generate/generator_model.h"
#include "core/mocap/trial.h"

namespace motion::testing_support {

// T0..T5 at 60 Hz, 4 s; weights heavy, heavier, heaviest and balances
// balanced, unbalanced in turn; participants P01 (T0-T3) and P02 (T4, T5);
// size M.
std::vector<Trial> labelled_synthetic_carries();

// The study's condition schema, `variant`, networks from `init_seed`, fitted
// on labelled_synthetic_carries() augmented x`augment_copies`;
// provenance["corpus"] = "test".
GeneratorModel untrained_generator_model(GanVariant variant = GanVariant::kWganGp, uint64_t init_seed = 5,
                                         int augment_copies = 2);

}  // namespace motion::testing_support
