#include "core/generate/duration_distance.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace motion {

double DurationDistanceTerm::offset_log(double distance_m) const {
  if (!fitted) return 0.0;
  return intercept_log + slope * (std::log(std::max(distance_m, 0.01)) - ref_log_m);
}

DurationDistanceTerm fit_duration_distance(const std::vector<double>& residual_log,
                                           const std::vector<double>& distance_m) {
  if (residual_log.size() != distance_m.size() || residual_log.size() < 3) {
    throw std::invalid_argument("fit_duration_distance: need at least 3 residuals, one distance each");
  }
  const auto n = static_cast<double>(residual_log.size());
  double mean_x = 0, mean_r = 0;
  std::vector<double> x;
  for (std::size_t i = 0; i < distance_m.size(); ++i) {
    if (!(distance_m[i] > 0) || !std::isfinite(residual_log[i])) {
      throw std::invalid_argument("fit_duration_distance: distances must be positive and residuals finite");
    }
    x.push_back(std::log(std::max(distance_m[i], 0.01)));
    mean_x += x.back() / n;
    mean_r += residual_log[i] / n;
  }
  double sxx = 0, sxr = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxx += (x[i] - mean_x) * (x[i] - mean_x);
    sxr += (x[i] - mean_x) * (residual_log[i] - mean_r);
  }
  if (!(sxx > 1e-12 * n)) throw std::invalid_argument("fit_duration_distance: the distances do not vary");
  DurationDistanceTerm t;
  t.slope = sxr / sxx;
  t.ref_log_m = mean_x;
  t.intercept_log = mean_r;
  t.fitted = true;
  double squared = 0;
  for (std::size_t i = 0; i < x.size(); ++i) squared += std::pow(residual_log[i] - t.offset_log(distance_m[i]), 2);
  t.residual_std_log = std::sqrt(squared / n);
  return t;
}

}  // namespace motion
