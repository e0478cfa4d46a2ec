// Hand-speed statistics of movements, computed the way
// ../shared/data/vicon-ue-adl/README.md describes them for the real drinking
// trials, to compare simulated kinematics with real ones: the speed of one
// marker, smoothed over 50 ms; a movement is a run of frames with speed above
// 10 % of the trial's peak lasting at least 150 ms; per movement its duration,
// peak speed, peak / mean speed and time to peak / duration.
#pragma once

#include <cstdint>
#include <vector>

#include "core/mocap/trial.h"

namespace motion::sim {

// Speed (m/s) of a marker at every frame: gaps filled linearly (held at the
// ends), positions smoothed by a centred moving average over smoothing_s,
// then central differences (one-sided at the ends). Empty when the marker has
// no sample.
std::vector<double> marker_speed(const Trial& trial, int64_t marker, double smoothing_s = 0.05);

struct Movement {
  int64_t first_frame = 0, last_frame = 0;  // inclusive
  double duration_s = 0;
  double peak_speed = 0;
  double mean_speed = 0;
  double peak_to_mean = 0;
  double time_to_peak = 0;  // (peak frame - first frame) / (last - first)
};

std::vector<Movement> find_movements(const std::vector<double>& speed, double rate_hz, double threshold = 0.10,
                                     double min_duration_s = 0.15);

}  // namespace motion::sim
