// Removal of marker spikes: the samples of a labelling fault.
//
// Optical capture systems now and then give a marker a wrong sample: two
// markers' labels exchanged for a few frames (a swap) or a reflection taken
// for the marker (a ghost). Either way the marker jumps away faster than any
// body part moves and, a few frames later, jumps back to where it was. Vicon
// Nexus and Qualisys list such samples for deletion before gap filling; so
// does this step:
//   a spike is a run of at most max_spike_s of present samples that the
//   marker enters with a jump faster than max_speed_mps from the last sample
//   before it and leaves with another such jump, back to within
//   max_speed_mps of that last sample (over the time between them).
// Its samples become gaps (NaN), which gap filling then fills like any
// occlusion. A jump with no return within max_spike_s (the marker really is
// elsewhere, or a long swap) is left alone.
//
// Human markers are far below the default limit: hands peak near 2-3 m/s in
// reaching and transport, feet near 4-5 m/s in walking; 6 m/s is 5 cm per
// frame at 120 Hz, less than the distance between any two markers of a pair.
#pragma once

#include <cstdint>

#include "core/mocap/trial.h"

namespace motion {

struct SpikeOptions {
  bool enabled = true;
  double max_speed_mps = 6.0;  // faster than any marker on a person
  double max_spike_s = 0.06;   // longest run that counts as a spike
};

struct SpikeReport {
  int64_t spikes = 0;   // runs removed
  int64_t samples = 0;  // samples made missing
};

// Removes the spikes of one marker column in place.
SpikeReport remove_marker_spikes(Trial& trial, int64_t marker, const SpikeOptions& options = {});
// Of every marker; throws std::invalid_argument for a non-positive rate or limits.
SpikeReport remove_spikes(Trial& trial, const SpikeOptions& options = {});

}  // namespace motion
