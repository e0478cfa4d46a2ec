// The excess of a per-marker statistic of generated motions over the real
// training motions', the common form of the generator's motion-statistic
// losses (roughness_loss.h, speed_loss.h):
//   L = sum_m relu(s_m / s*_m - 1)
// so generated markers at or below the real statistic cost nothing.
#pragma once

#include <array>
#include <stdexcept>
#include <string>

#include "core/mocap/naming/markers.h"
#include "core/ops/activation.h"
#include "core/ops/elementwise.h"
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

}  // namespace motion
