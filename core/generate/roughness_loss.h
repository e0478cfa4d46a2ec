// A loss against jitter, for the generator's loss (wgan_trainer.h,
// roughness_weight): generated markers must not shake more than real ones.
// The critic lets frame-to-frame noise through (measured: generated bowl
// and pelvis speeds several standard deviations above the real ones in the
// kinematic feature space, kinematic_metrics.h).
//
// A marker's roughness over a set of motions is the mean, over motions and
// inner frames, of its squared second difference,
//   r_m = mean |p_m(t+1) - 2 p_m(t) + p_m(t-1)|^2     (cm^2, metres undone),
// and the loss is the excess over the real training motions' roughness,
//   L = sum_m relu(r_m / r*_m - 1),
// so motions as smooth as the real ones cost nothing and smoother ones are
// not pushed further.
#pragma once

#include <array>

#include "core/generate/marker_excess.h"
#include "core/mocap/naming/markers.h"
#include "core/mocap/preprocessing/normalization.h"
#include "core/tensor/tensor.h"

namespace motion {

using MarkerRoughness = MarkerStatistic;

// r_m of motions (N, T >= 3, 48) normalised with `normalization`, without a graph.
MarkerRoughness marker_roughness(const TensorF& motions, const FeatureNormalization& normalization);

// motions (B, T >= 3, 48) -> scalar L against `real` (every r*_m > 0). Throws
// std::invalid_argument for other shapes, a normalisation without 48
// features or a non-positive real roughness.
template <typename T>
Tensor<T> roughness_excess_loss(const Tensor<T>& motions, const FeatureNormalization& normalization,
                                const MarkerRoughness& real);

}  // namespace motion
