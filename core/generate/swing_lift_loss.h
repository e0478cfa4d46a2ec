// A geometric loss that lifts moving toes (a swing), for the generator's loss
// (wgan_trainer.h, swing_lift_weight): the planted-toe sliding metric
// (core/eval/motion_plausibility.h) counts a toe step as planted when both
// its ends lie within kPlantedHeight of the toe's lowest height in the motion,
// and real toes that move are lifted, while the generator's glide low.
//
// For each toe marker (LTOE, RTOE) of each motion, a frame step t -> t+1 is
// moving when the toe's horizontal step is at least kSwingStepCm. Of a moving
// step, the higher end (chosen from the values, a constant) should stand at
// least kSwingLiftCm above the toe's lowest height h_lo (the lowest frame's
// height, in the graph):
//   L = sum_{moving steps} max(0, kSwingLiftCm - (h_hi - h_lo))^2 / max(1, #moving)
// in cm^2 per moving step. A step that lands or takes off (one end low) costs
// nothing once its other end is lifted; a still toe costs nothing. Heights
// are undone from the model's z-scoring.
#pragma once

#include "core/mocap/preprocessing/normalization.h"
#include "core/tensor/tensor.h"

namespace motion {

inline constexpr double kSwingStepCm = 1.5;  // about 3.5 x real planted toes' step at the study's rate
inline constexpr double kSwingLiftCm = 2.5;  // just above the planted band (2 cm)

// motions (B, T >= 2, 48), normalised with `normalization` -> scalar (cm^2).
template <typename T>
Tensor<T> swing_lift_loss(const Tensor<T>& motions, const FeatureNormalization& normalization);

}  // namespace motion
