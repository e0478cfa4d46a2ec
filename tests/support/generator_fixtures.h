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

// The same with the four scene inputs (scene_condition.h) beside the study's
// schema: bowl_end_x_m and bowl_end_y_m in [-3, 3] (defaults 1, 0), both
// table heights in [0.55, 1.05] (defaults 0.75), and a duration distance term
// of slope 0.5 (durations grow with the square root of the carry distance).
GeneratorModel untrained_scene_generator_model(uint64_t init_seed = 5);

}  // namespace motion::testing_support
