// The excess of a per-marker statistic of generated motions over the real
// training motions', the common form of the generator's motion-statistic
// losses (roughness_loss.h, speed_loss.h):
//   L = sum_m relu(s_m / s*_m - 1)
// so generated markers at or below the real statistic cost nothing; and the
// squared frame differences of a marker in cm that both statistics are made of.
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

// statistic(m): s_m as a scalar tensor with its graph; `real`: s*_m, every
// one > 0 (std::invalid_argument naming `loss` otherwise).
template <typename T, typename Statistic>
Tensor<T> marker_excess(const MarkerStatistic& real, Statistic statistic, const char* loss) {
  for (double r : real) {
    if (!(r > 0)) throw std::invalid_argument(std::string(loss) + ": every real marker statistic must be > 0");
  }
  Tensor<T> total;
  for (int m = 0; m < kMarkerCount; ++m) {
    const Tensor<T> s = statistic(m);
    const Tensor<T> excess =
        relu(add_scalar(mul_scalar(s, static_cast<T>(1.0 / real[static_cast<std::size_t>(m)])), T(-1)));
    total = total.defined() ? add(total, excess) : excess;
  }
  return total;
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

}  // namespace motion
