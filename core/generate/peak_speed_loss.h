// A loss against motions without real peaks, for the generator's loss
// (wgan_trainer.h, peak_speed_weight): each marker's fastest frame step in a
// motion should be as fast as in real motions. With the speed and roughness
// losses the generated markers move no more, and no more jerkily, than real
// ones on average, and their fastest steps fall short: in the kinematic
// feature space (kinematic_metrics.h) the toes' top speeds are 1.4-1.9
// standard deviations below real, the hands' and head's 0.3-0.4: the feet
// glide where real ones stand and then swing.
//
// A marker's peak over a set of motions is the mean, over motions, of its
// largest smoothed step length
//   p_m = mean_b max_t sqrt(|p_m(b, t+1) - p_m(b, t)|^2 + e^2)   (cm, metres
//                                                                 undone,
//                                                                 e = 0.01 cm),
// and the loss is the shortfall against the real training motions' peak,
//   L = sum_m relu(1 - p_m / p*_m),
// so motions whose peaks reach the real ones cost nothing and faster ones are
// not pushed further. The gradient reaches each motion's fastest step only
// (max is a gather, linear: first and second order are defined).
#pragma once

#include "core/generate/marker_excess.h"
#include "core/mocap/preprocessing/normalization.h"
#include "core/tensor/tensor.h"

namespace motion {

using MarkerPeak = MarkerStatistic;

// p_m of motions (N, T >= 2, 48) normalised with `normalization`, taken in
// chunks of motions without a graph.
MarkerPeak marker_peak_step(const TensorF& motions, const FeatureNormalization& normalization);

// motions (B, T >= 2, 48) -> scalar L against `real` (every p*_m > 0). Throws
// std::invalid_argument for other shapes, a normalisation without 48
// features or a non-positive real peak.
template <typename T>
Tensor<T> peak_speed_shortfall_loss(const Tensor<T>& motions, const FeatureNormalization& normalization,
                                    const MarkerPeak& real);

}  // namespace motion
