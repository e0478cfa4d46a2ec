// Reading toe markers' values out of normalised generated motions, for the
// losses on the feet (foot_contact_loss.h, swing_lift_loss.h): the toes'
// marker indices, a coordinate in metres, and a toe's lowest frame.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "core/generate/centimetres.h"
#include "core/mocap/naming/markers.h"
#include "core/mocap/preprocessing/normalization.h"
#include "core/tensor/tensor.h"

namespace motion {

inline constexpr int kToeMarkers[] = {13, 14};  // LTOE, RTOE

// Coordinate `axis` of marker `m` at frame t of motion b of `motions`
// (B, T, 48), undone from `normalization`, in metres.
template <typename T>
double marker_metres(const Tensor<T>& motions, const FeatureNormalization& normalization, int64_t b, int64_t t, int m,
                     int axis) {
  const auto column = static_cast<std::size_t>(3 * m + axis);
  const double value = static_cast<double>(motions.data()[(b * motions.size(1) + t) * kFeatureCount + 3 * m + axis]);
  return value * normalization.stddev()[column] + normalization.mean()[column];
}

// Marker `m`'s horizontal step from frame t to t + 1 of motion b, in cm.
template <typename T>
double horizontal_step_cm(const Tensor<T>& motions, const FeatureNormalization& normalization, int64_t b, int64_t t,
                          int m) {
  const double dx =
      marker_metres(motions, normalization, b, t + 1, m, 0) - marker_metres(motions, normalization, b, t, m, 0);
  const double dy =
      marker_metres(motions, normalization, b, t + 1, m, 1) - marker_metres(motions, normalization, b, t, m, 1);
  return std::hypot(dx, dy) * kMetresToCm;
}

// The first frame of marker `m`'s lowest height in motion b.
template <typename T>
int64_t lowest_frame(const Tensor<T>& motions, const FeatureNormalization& normalization, int64_t b, int m) {
  int64_t lowest = 0;
  for (int64_t t = 1; t < motions.size(1); ++t) {
    if (marker_metres(motions, normalization, b, t, m, 2) < marker_metres(motions, normalization, b, lowest, m, 2))
      lowest = t;
  }
  return lowest;
}

}  // namespace motion
