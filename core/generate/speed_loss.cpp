#include "core/generate/speed_loss.h"

#include <cmath>
#include <stdexcept>

#include "core/generate/marker_excess.h"
#include "core/ops/elementwise.h"
#include "core/ops/reduction.h"
#include "core/ops/shape_ops.h"

namespace motion {

MarkerStep marker_step(const TensorF& motions, const FeatureNormalization& n) {
  check_marker_motions(motions, 2, n, "speed loss");
  const int64_t count = motions.size(0), frames = motions.size(1);
  MarkerStep s{};
  for (int m = 0; m < kMarkerCount; ++m) {
    double sum = 0;
    for (int64_t b = 0; b < count; ++b) {
      for (int64_t t = 0; t + 1 < frames; ++t) {
        double squared = kStillStepCm * kStillStepCm;
        for (int a = 0; a < 3; ++a) {
          const int column = 3 * m + a;
          const float* p = motions.data() + (b * frames + t) * kFeatureCount + column;
          const double d = (static_cast<double>(p[kFeatureCount]) - p[0]) *
                           n.stddev()[static_cast<std::size_t>(column)] * kMetresToCm;
          squared += d * d;
        }
        sum += std::sqrt(squared);
      }
    }
    s[static_cast<std::size_t>(m)] = sum / static_cast<double>(count * (frames - 1));
  }
  return s;
}

template <typename T>
Tensor<T> speed_excess_loss(const Tensor<T>& motions, const FeatureNormalization& n, const MarkerStep& real) {
  check_marker_motions(motions, 2, n, "speed loss");
  return marker_excess<T>(
      real, [&](int m) { return mean(smoothed_step_lengths_cm(motions, n, m)); }, "speed_excess_loss");
}

template TensorF speed_excess_loss(const TensorF&, const FeatureNormalization&, const MarkerStep&);
template TensorD speed_excess_loss(const TensorD&, const FeatureNormalization&, const MarkerStep&);

}  // namespace motion
