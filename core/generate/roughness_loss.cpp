#include "core/generate/roughness_loss.h"

#include <stdexcept>

#include "core/generate/marker_excess.h"
#include "core/ops/elementwise.h"
#include "core/ops/reduction.h"
#include "core/ops/shape_ops.h"

namespace motion {
namespace {

// Marker m's squared second differences summed over the axes, in cm^2: (B, T - 2, 1).
template <typename T>
Tensor<T> squared_second_difference(const Tensor<T>& motions, const FeatureNormalization& n, int m) {
  const int64_t frames = motions.size(1);
  return squared_differences_cm(motions, n, m, [frames](const Tensor<T>& x) {
    return add(sub(slice(x, 1, 2, frames - 2), mul_scalar(slice(x, 1, 1, frames - 2), T(2))),
               slice(x, 1, 0, frames - 2));
  });
}

}  // namespace

MarkerRoughness marker_roughness(const TensorF& motions, const FeatureNormalization& n) {
  check_marker_motions(motions, 3, n, "roughness");
  const int64_t count = motions.size(0), frames = motions.size(1);
  MarkerRoughness r{};
  for (int m = 0; m < kMarkerCount; ++m) {
    double sum = 0;
    for (int64_t b = 0; b < count; ++b) {
      for (int64_t t = 1; t + 1 < frames; ++t) {
        for (int a = 0; a < 3; ++a) {
          const int column = 3 * m + a;
          const float* p = motions.data() + (b * frames + t) * kFeatureCount + column;
          const double d2 = (static_cast<double>(p[kFeatureCount]) - 2.0 * p[0] + p[-kFeatureCount]) *
                            n.stddev()[static_cast<std::size_t>(column)] * kMetresToCm;
          sum += d2 * d2;
        }
      }
    }
    r[static_cast<std::size_t>(m)] = sum / static_cast<double>(count * (frames - 2));
  }
  return r;
}

template <typename T>
Tensor<T> roughness_excess_loss(const Tensor<T>& motions, const FeatureNormalization& n, const MarkerRoughness& real) {
  check_marker_motions(motions, 3, n, "roughness");
  return marker_excess<T>(
      real, [&](int m) { return mean(squared_second_difference(motions, n, m)); }, "roughness_excess_loss");
}

template TensorF roughness_excess_loss(const TensorF&, const FeatureNormalization&, const MarkerRoughness&);
template TensorD roughness_excess_loss(const TensorD&, const FeatureNormalization&, const MarkerRoughness&);

}  // namespace motion
