// The excess of a per-marker statistic of generated motions over the real
// training motions', or its shortfall, the common form of the generator's
// motion-statistic losses (roughness_loss.h, speed_loss.h,
// peak_speed_loss.h):
//   L = sum_m relu(s_m / s*_m - 1)   or   L = sum_m relu(1 - s_m / s*_m)
// so generated markers on the allowed side of the real statistic cost
// nothing; and the squared frame differences and smoothed step lengths of a
// marker in cm that the statistics are made of.
#pragma once

#include <array>
#include <stdexcept>
#include <string>

#include "core/generate/centimetres.h"
#include "core/mocap/naming/markers.h"
#include "core/mocap/preprocessing/normalization.h"
#include "core/ops/activation.h"
#include "core/ops/elementwise.h"
#include "core/ops/shape_ops.h"
#include "core/tensor/tensor.h"

namespace motion {

using MarkerStatistic = std::array<double, kMarkerCount>;

// sum_m relu(sign (s_m / s*_m - 1)): the excess (sign 1) or the shortfall
// (sign -1) of statistic(m), s_m as a scalar tensor with its graph, against
// `real`: s*_m, every one > 0 (std::invalid_argument naming `loss` otherwise).
template <typename T, typename Statistic>
Tensor<T> marker_ratio_gap(const MarkerStatistic& real, Statistic statistic, double sign, const char* loss) {
  for (double r : real) {
    if (!(r > 0)) throw std::invalid_argument(std::string(loss) + ": every real marker statistic must be > 0");
  }
  Tensor<T> total;
  for (int m = 0; m < kMarkerCount; ++m) {
    const Tensor<T> s = statistic(m);
    const Tensor<T> gap = relu(
        add_scalar(mul_scalar(s, static_cast<T>(sign / real[static_cast<std::size_t>(m)])), static_cast<T>(-sign)));
    total = total.defined() ? add(total, gap) : gap;
  }
  return total;
}

// L = sum_m relu(s_m / s*_m - 1) (marker_ratio_gap).
template <typename T, typename Statistic>
Tensor<T> marker_excess(const MarkerStatistic& real, Statistic statistic, const char* loss) {
  return marker_ratio_gap<T>(real, statistic, 1.0, loss);
}

// L = sum_m relu(1 - s_m / s*_m) (marker_ratio_gap).
template <typename T, typename Statistic>
Tensor<T> marker_shortfall(const MarkerStatistic& real, Statistic statistic, const char* loss) {
  return marker_ratio_gap<T>(real, statistic, -1.0, loss);
}

// Throws std::invalid_argument naming `loss` unless motions is (B, T >= min_frames, 48) and the
// normalisation has 48 features.
template <typename Motions>
void check_marker_motions(const Motions& motions, int64_t min_frames, const FeatureNormalization& n, const char* loss) {
  if (motions.dim() != 3 || motions.size(1) < min_frames || motions.size(2) != kFeatureCount) {
    throw std::invalid_argument(std::string(loss) + ": motions must be (B, T >= " + std::to_string(min_frames) +
                                ", 48)");
  }
  if (n.features() != kFeatureCount) {
    throw std::invalid_argument(std::string(loss) + ": the normalisation must have 48 features");
  }
}

// Sum over the three axes of square(difference(x)), x marker m's coordinate
// along the axis in cm (the normalisation undone), a (B, T, 1) track, and
// difference a map from it to its frame differences.
template <typename T, typename Difference>
Tensor<T> squared_differences_cm(const Tensor<T>& motions, const FeatureNormalization& n, int m,
                                 Difference difference) {
  Tensor<T> total;
  for (int a = 0; a < 3; ++a) {
    const auto column = static_cast<std::size_t>(3 * m + a);
    const Tensor<T> x = mul_scalar(slice(motions, 2, static_cast<int64_t>(column), 1),
                                   static_cast<T>(n.stddev()[column] * kMetresToCm));
    const Tensor<T> d = difference(x);
    total = total.defined() ? add(total, square(d)) : square(d);
  }
  return total;
}

// Marker m's smoothed step lengths in cm, sqrt(|p(t+1) - p(t)|^2 + e^2) with
// e = kStillStepCm (it keeps the length differentiable, first and second
// order, where the marker stands still): (B, T - 1, 1).
inline constexpr double kStillStepCm = 0.01;

template <typename T>
Tensor<T> smoothed_step_lengths_cm(const Tensor<T>& motions, const FeatureNormalization& n, int m) {
  const int64_t frames = motions.size(1);
  const Tensor<T> squared = squared_differences_cm(motions, n, m, [frames](const Tensor<T>& x) {
    return sub(slice(x, 1, 1, frames - 1), slice(x, 1, 0, frames - 1));
  });
  return sqrt(add_scalar(squared, static_cast<T>(kStillStepCm * kStillStepCm)));
}

}  // namespace motion
