// A geometric loss that keeps the hands and the bowl out of the torso, for
// the generator's loss (wgan_trainer.h, clearance_weight). It penalises what
// the strict plausibility check (strict_plausibility.h) counts as "hand
// through the torso" and "bowl through the body", at the same instants: every
// frame and kSubsteps linear in-between positions of two frames.
//
// At each instant, the torso box (torso_box.h) of the generated torso markers
// is grown by a margin per point: kHandClearanceM for LHND and RHND,
// kBowlBallRadius + kBowlClearanceM for BOWL (its ball, plus the same
// clearance). A point inside the grown box at depth d0 (metres, to the
// nearest face, outward normal n) costs
//   (d0 - n . (p - p0))^2     (in cm^2; p0 the point as generated)
// which is d0^2 at the generated point, and whose gradient moves the point
// out through that face. The loss is the sum over points and instants, a
// mean over the batch (cm^2 per motion). The box and the faces are taken as
// they are (no gradient through the torso markers): the loss moves the hands
// and the bowl, not the torso.
#pragma once

#include "core/mocap/preprocessing/normalization.h"
#include "core/tensor/tensor.h"

namespace motion {

inline constexpr double kHandClearanceM = 0.01;
inline constexpr double kBowlClearanceM = 0.01;

// motions (B, T >= 2, 48) normalised with `normalization` -> scalar (cm^2 per
// motion). Throws std::invalid_argument for other shapes or a normalisation
// without 48 features.
template <typename T>
Tensor<T> torso_clearance_loss(const Tensor<T>& motions, const FeatureNormalization& normalization);

}  // namespace motion
