#include "core/generate/peak_speed_loss.h"

#include <algorithm>
#include <stdexcept>

#include "core/generate/marker_excess.h"
#include "core/ops/pooling.h"
#include "core/ops/reduction.h"
#include "core/ops/shape_ops.h"

namespace motion {
namespace {

constexpr int64_t kChunkMotions = 1024;  // motions per pass of marker_peak_step

// Marker m's largest smoothed step length in cm in each motion: (B, 1, 1).
template <typename T>
Tensor<T> peak_steps(const Tensor<T>& motions, const FeatureNormalization& n, int m) {
  const int64_t count = motions.size(0), steps = motions.size(1) - 1;
  const Tensor<T> lengths = reshape(smoothed_step_lengths_cm(motions, n, m), {count, 1, steps});
  return max_pool1d(lengths, steps, steps);
}

}  // namespace

MarkerPeak marker_peak_step(const TensorF& motions, const FeatureNormalization& n) {
  check_marker_motions(motions, 2, n, "peak speed loss");
  const int64_t count = motions.size(0);
  if (count == 0) throw std::invalid_argument("peak speed loss: no motions");
  MarkerPeak sum{};
  for (int64_t start = 0; start < count; start += kChunkMotions) {
    const TensorF chunk = slice(motions, 0, start, std::min(kChunkMotions, count - start));
    for (int m = 0; m < kMarkerCount; ++m) {
      const TensorF peaks = peak_steps(chunk, n, m);
      for (int64_t b = 0; b < peaks.numel(); ++b) sum[static_cast<std::size_t>(m)] += peaks.data()[b];
    }
  }
  for (double& s : sum) s /= static_cast<double>(count);
  return sum;
}

template <typename T>
Tensor<T> peak_speed_shortfall_loss(const Tensor<T>& motions, const FeatureNormalization& n, const MarkerPeak& real) {
  check_marker_motions(motions, 2, n, "peak speed loss");
  return marker_shortfall<T>(
      real, [&](int m) { return mean(peak_steps(motions, n, m)); }, "peak_speed_shortfall_loss");
}

template TensorF peak_speed_shortfall_loss(const TensorF&, const FeatureNormalization&, const MarkerPeak&);
template TensorD peak_speed_shortfall_loss(const TensorD&, const FeatureNormalization&, const MarkerPeak&);

}  // namespace motion
