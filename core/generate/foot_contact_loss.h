// A geometric loss that keeps planted feet still (after the foot-contact
// loss of MDM, Tevet et al. 2023, "Human Motion Diffusion Model"), for the
// generator's loss (wgan_trainer.h, foot_contact_weight).
//
// For each toe marker (LTOE, RTOE) of each motion, a frame step t -> t+1 is
// planted when the toe's height at both ends lies within kPlantedHeight of
// its lowest height in that motion (the foot sliding metric's definition,
// core/eval/motion_plausibility.h) and, when max_step_cm > 0, the toe's
// horizontal step is shorter than max_step_cm: a faster step near the floor
// is a swing, free as a lifted one. The loss is the mean squared horizontal
// displacement of planted steps, in cm^2 per frame step:
//   L = sum_{toe, b, t} w_btk |x_{b,t+1,k} - x_{b,t,k}|^2_xy / max(1, sum w)
// With lift_cm 0 the plant mask w is computed from the values, as a
// constant: no gradient flows through which steps count as planted, only
// through the displacements (so the generator cannot lower the loss by
// lifting the feet, only by keeping planted feet still). With lift_cm > 0 a
// step's weight is soft, w = r_t r_{t+1} with r_t = max(0, 1 - (h_t -
// h_lowest) / lift_cm) for the toe's height h, times the step limit's mask,
// and the gradient reaches the heights and the weighted mean's denominator
// (when sum w is at least 1): a step sliding more than the mean lowers the
// loss by rising (a swing), one sliding less by sinking (a plant), and either
// by sliding less. Displacements and heights are undone from the
// model's z-scoring: dx = (x'_{t+1} - x'_t) std_column.
#pragma once

#include "core/eval/motion_plausibility.h"
#include "core/mocap/preprocessing/normalization.h"
#include "core/tensor/tensor.h"

namespace motion {

// motions (B, T, 48), normalised with `normalization` -> scalar (cm^2).
// max_step_cm 0 counts every step near the floor; lift_cm 0 keeps the
// constant mask; negative values are refused.
template <typename T>
Tensor<T> foot_contact_loss(const Tensor<T>& motions, const FeatureNormalization& normalization, double max_step_cm = 0,
                            double lift_cm = 0);

}  // namespace motion
