// Trials on the wire: a Trial as a motion.v1.Sequence and back.
#pragma once

#include <string>

#include "core/mocap/trial.h"
#include "motion/v1/motion.pb.h"

namespace motion::client {

// The points of the trial that `point_set` names (markers, the default: the
// canonical 16; a tracker's set: its joints and BOWL, point_sets.h), others
// dropped, subject prefixes stripped, the first of duplicate names kept, as
// float32 metres in frame-major x,y,z order, with Sequence.point_set set and
// the trial's frame times (a timed file's) as timestamps_s.
// Throws std::runtime_error when the trial has none of them, and
// std::invalid_argument for an unknown point set.
motion::v1::Sequence to_sequence(const Trial& trial, const std::string& point_set = "");

// A wire sequence as a trial (no marker names: the canonical 16).
Trial to_trial(const motion::v1::Sequence& sequence);

}  // namespace motion::client
