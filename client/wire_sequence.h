// Trials on the wire: a Trial as a motion.v1.Sequence and back.
#pragma once

#include "core/mocap/trial.h"
#include "motion/v1/motion.pb.h"

namespace motion::client {

// The canonical markers of the trial only (others dropped, subject prefixes
// stripped, the first of duplicate names kept), as float32 metres in
// frame-major x,y,z order. Throws std::runtime_error when the trial has none
// of the canonical 16 markers.
motion::v1::Sequence to_sequence(const Trial& trial);

// A wire sequence as a trial (no marker names: the canonical 16).
Trial to_trial(const motion::v1::Sequence& sequence);

}  // namespace motion::client
