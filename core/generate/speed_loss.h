// A loss against restless motion, for the generator's loss (wgan_trainer.h,
// speed_weight): generated markers must not travel further per frame than
// real ones. With the scene height loss the critic lets the carries through
// with the bowl, pelvis, hands and head moving faster on average than real
// (0.7-0.9 standard deviations of the mean speed in the kinematic feature
// space, kinematic_metrics.h) while their top speeds match: the markers keep
// moving where real people hold still, which the roughness loss, on second
// differences, does not see.
//
// A marker's step over a set of motions is the mean, over motions and frame
// steps, of its smoothed step length
//   s_m = mean sqrt(|p_m(t+1) - p_m(t)|^2 + e^2)     (cm, metres undone,
//                                                     e = 0.01 cm),
// and the loss is the excess over the real training motions' step,
//   L = sum_m relu(s_m / s*_m - 1),
// so motions as calm as the real ones cost nothing and calmer ones are not
// pushed further. e keeps the length differentiable (first and second order)
// where a marker stands still.
#pragma once

#include <array>

#include "core/generate/marker_excess.h"
#include "core/mocap/naming/markers.h"
#include "core/mocap/preprocessing/normalization.h"
#include "core/tensor/tensor.h"

namespace motion {

using MarkerStep = MarkerStatistic;

// s_m of motions (N, T >= 2, 48) normalised with `normalization`, without a graph.
MarkerStep marker_step(const TensorF& motions, const FeatureNormalization& normalization);

// motions (B, T >= 2, 48) -> scalar L against `real` (every s*_m > 0). Throws
// std::invalid_argument for other shapes, a normalisation without 48
// features or a non-positive real step.
template <typename T>
Tensor<T> speed_excess_loss(const Tensor<T>& motions, const FeatureNormalization& normalization,
                            const MarkerStep& real);

}  // namespace motion
