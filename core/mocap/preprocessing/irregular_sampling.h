// A sequence sampled at irregular times (a tracker's frames with jitter and
// drops) as a trial at its nominal rate: frame k at t0 + k / rate, where t0
// is the first sample's time, up to the last sample. Each coordinate is
// interpolated linearly between the two samples around the frame's time; a
// frame between two samples further apart than max_gap_s (dropped frames) is
// a gap (NaN), which gap filling (gap_filling.h) may then bridge.
#pragma once

#include <cstdint>
#include <vector>

#include "core/mocap/trial.h"

namespace motion {

struct IrregularSamplingOptions {
  double max_gap_s = 0.25;       // samples further apart leave a gap between them
  int64_t max_frames = 1000000;  // of the result; more throws
};

// `times_s` has one time per frame of `trial`, finite and strictly increasing;
// `trial.frame_rate_hz` is the nominal rate. Throws std::invalid_argument naming
// the first bad time ("timestamps_s[i]: ...") or the frame limit.
Trial resample_to_nominal_rate(const Trial& trial, const std::vector<double>& times_s,
                               const IrregularSamplingOptions& options = {});

}  // namespace motion
