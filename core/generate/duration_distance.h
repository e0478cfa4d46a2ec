// How much longer a carry lasts the farther the bowl goes: the duration
// model's distance term, for generators with scene inputs.
//
//   log d = m[cell] + b + slope (log D - ref_log) + e
//
// with m the per-cell mean log-duration (DurationModel), D the horizontal
// distance from the bowl's start to its end (metres, scene_condition.h) and
// ref_log the training trials' mean log D. b and slope are least squares on
// the residuals log d - m[cell] of the real training trials (b is near 0); residual_std_log is
// the spread left after it. A carry's distance is what its request asks for,
// so the generated duration follows the scene before any motion is seen.
#pragma once

#include <vector>

namespace motion {

struct DurationDistanceTerm {
  double intercept_log = 0;
  double slope = 0;
  double ref_log_m = 0;
  double residual_std_log = 0;
  bool fitted = false;

  // b + slope (log D - ref_log); 0 when not fitted. D below 1 cm counts as 1 cm.
  double offset_log(double distance_m) const;
  bool operator==(const DurationDistanceTerm&) const = default;
};

// From per-trial residuals (log duration less the cell mean) and distances
// (same length, at least 3, distances > 0). Throws std::invalid_argument
// otherwise, and when the distances do not vary (every log D within 1e-6).
DurationDistanceTerm fit_duration_distance(const std::vector<double>& residual_log,
                                           const std::vector<double>& distance_m);

}  // namespace motion
