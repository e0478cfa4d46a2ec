// The checks both trial writers make before they write: a trial that passes
// them reads back with the same names, sizes and values (within the format's
// precision), because it satisfies every rule the readers enforce.
#pragma once

#include <string_view>

#include "core/mocap/trial.h"

namespace motion {

// Throws std::invalid_argument ("<format> writer: <problem>") unless: the
// frame rate is finite and > 0; there are 1..kMaxMocapMarkers markers and
// 1..kMaxMocapFrames frames, within kMaxMocapCoordinates; positions has
// frames x markers x 3 values, each finite or NaN (no infinities); marker
// names are non-empty, unique, free of ':' (the readers would take the text
// before it for a subject prefix), ',' and control characters, and do not
// start or end with white space (the readers trim it).
void check_trial_for_writing(const Trial& trial, std::string_view format);

}  // namespace motion
