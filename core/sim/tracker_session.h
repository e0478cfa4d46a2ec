// A participant's session (session.h) as a body tracker sees it: the same
// trials, placements, bridges and carries as the markers' session, but the
// tracker's points with its errors (tracker_trial.h) over the whole recording.
//
// The markers' session fixes where each trial goes and how long each bridge
// lasts. Each trial's exact joints (tracker_joints.h) are sampled at the
// markers' rate and joined the same way (join_like), so the joints move with
// the markers. The tracker then samples that recording at its own rate: frame
// f at f / rate_hz plus its jitter (interpolated linearly between the exact
// frames), with noise, drops, swaps, lost limbs and the bowl detector's
// errors of TrackerEffects, seen from one camera for the whole session (in
// front of the first trial's start position). The recording's timestamps_s
// are the frames' actual times (strictly increasing).
//
// The carries are the markers' session's: the same trials, labels and times
// (start_s, end_s), their frames those times at the tracker's rate, rounded.
#pragma once

#include "core/sim/corpus.h"
#include "core/sim/session.h"

namespace motion::sim {

// plan.config.tracker names the set and its errors; throws std::invalid_argument for the markers' set.
Session simulate_tracker_session(const CorpusPlan& plan, int participant, const SessionOptions& options = {});

// `exact` (the exact points at a high rate, BOWL last) as the tracker samples it, its errors drawn from `seed`.
Trial track_recording(const Trial& exact, const TrackerOptions& options, const Eigen::Vector3d& camera, uint64_t seed);

}  // namespace motion::sim
