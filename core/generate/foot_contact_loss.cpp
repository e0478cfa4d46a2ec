#include "core/generate/foot_contact_loss.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "core/generate/toe_values.h"
#include "core/mocap/naming/markers.h"
#include "core/ops/activation.h"
#include "core/ops/elementwise.h"
#include "core/ops/reduction.h"
#include "core/ops/shape_ops.h"

namespace motion {

namespace {

// Whether toe marker `m`'s step t -> t+1 of motion b moves less than
// max_step_cm horizontally (every step does when max_step_cm is 0).
template <typename T>
bool within_step_limit(const Tensor<T>& motions, const FeatureNormalization& normalization, int64_t b, int64_t t, int m,
                       double max_step_cm) {
  if (!(max_step_cm > 0)) return true;
  return horizontal_step_cm(motions, normalization, b, t, m) < max_step_cm;
}

// The constant plant mask (B, T-1, 1) of toe marker `m`: both ends within
// kPlantedHeight of the lowest height, and within the step limit.
template <typename T>
Tensor<T> plant_mask(const Tensor<T>& motions, int m, const FeatureNormalization& normalization, double max_step_cm) {
  const int64_t b_count = motions.size(0), frames = motions.size(1);
  Tensor<T> mask = Tensor<T>::zeros({b_count, frames - 1, 1});
  std::vector<double> height(static_cast<std::size_t>(frames));
  for (int64_t b = 0; b < b_count; ++b) {
    for (int64_t t = 0; t < frames; ++t)
      height[static_cast<std::size_t>(t)] = marker_metres(motions, normalization, b, t, m, 2);
    const double lowest = height[static_cast<std::size_t>(lowest_frame(motions, normalization, b, m))];
    for (int64_t t = 0; t + 1 < frames; ++t) {
      const bool planted = height[static_cast<std::size_t>(t)] <= lowest + kPlantedHeight &&
                           height[static_cast<std::size_t>(t + 1)] <= lowest + kPlantedHeight &&
                           within_step_limit(motions, normalization, b, t, m, max_step_cm);
      mask.data()[b * (frames - 1) + t] = planted ? T(1) : T(0);
    }
  }
  return mask;
}

// The soft plant weight (B, T-1, 1) of toe marker `m`: per frame
// r = max(0, 1 - (h - h_lowest) / lift_cm), a function of the heights (the
// lowest frame's too); a step weighs r_t r_{t+1}, times the step limit's
// constant mask.
template <typename T>
Tensor<T> soft_plant_weight(const Tensor<T>& motions, int m, const FeatureNormalization& normalization,
                            double max_step_cm, double lift_cm) {
  const int64_t b_count = motions.size(0), frames = motions.size(1);
  const int column = 3 * m + 2;
  auto lowest_index = std::make_shared<std::vector<int64_t>>(static_cast<std::size_t>(b_count * frames));
  Tensor<T> limit = Tensor<T>::zeros({b_count, frames - 1, 1});
  for (int64_t b = 0; b < b_count; ++b) {
    const int64_t lowest = lowest_frame(motions, normalization, b, m);
    for (int64_t t = 0; t < frames; ++t)
      (*lowest_index)[static_cast<std::size_t>(b * frames + t)] = (b * frames + lowest) * kFeatureCount + column;
    for (int64_t t = 0; t + 1 < frames; ++t)
      limit.data()[b * (frames - 1) + t] =
          within_step_limit(motions, normalization, b, t, m, max_step_cm) ? T(1) : T(0);
  }
  const Tensor<T> above = sub(slice(motions, 2, column, 1), gather(motions, lowest_index, {b_count, frames, 1}));
  const auto per_unit =
      static_cast<T>(normalization.stddev()[static_cast<std::size_t>(column)] * kMetresToCm / lift_cm);
  const Tensor<T> r = relu(add_scalar(mul_scalar(above, -per_unit), T(1)));
  return mul_constant(mul(slice(r, 1, 1, frames - 1), slice(r, 1, 0, frames - 1)), limit);
}

}  // namespace

template <typename T>
Tensor<T> foot_contact_loss(const Tensor<T>& motions, const FeatureNormalization& normalization, double max_step_cm,
                            double lift_cm) {
  if (motions.dim() != 3 || motions.size(2) != kFeatureCount || motions.size(1) < 2) {
    throw std::invalid_argument("foot_contact_loss: motions must be (B, T >= 2, 48)");
  }
  if (normalization.features() != kFeatureCount) {
    throw std::invalid_argument("foot_contact_loss: the normalisation must have 48 features");
  }
  if (!(max_step_cm >= 0)) throw std::invalid_argument("foot_contact_loss: max_step_cm must be >= 0");
  if (!(lift_cm >= 0)) throw std::invalid_argument("foot_contact_loss: lift_cm must be >= 0");
  const int64_t frames = motions.size(1);
  const bool soft = lift_cm > 0;
  Tensor<T> total, soft_weight_sum;
  double planted_steps = 0;
  for (int m : kToeMarkers) {
    const Tensor<T> mask = soft ? soft_plant_weight(motions, m, normalization, max_step_cm, lift_cm)
                                : plant_mask(motions, m, normalization, max_step_cm);
    for (int64_t i = 0; i < mask.numel(); ++i) planted_steps += static_cast<double>(mask.data()[i]);
    if (soft) soft_weight_sum = soft_weight_sum.defined() ? add(soft_weight_sum, sum(mask)) : sum(mask);
    for (int axis = 0; axis < 2; ++axis) {
      const int column = 3 * m + axis;
      const Tensor<T> x = slice(motions, 2, column, 1);
      const auto scale = static_cast<T>(normalization.stddev()[static_cast<std::size_t>(column)] * kMetresToCm);
      const Tensor<T> step = mul_scalar(sub(slice(x, 1, 1, frames - 1), slice(x, 1, 0, frames - 1)), scale);
      const Tensor<T> term = sum(soft ? mul(square(step), mask) : mul_constant(square(step), mask));
      total = total.defined() ? add(total, term) : term;
    }
  }
  if (soft && planted_steps >= 1) return div(total, soft_weight_sum);
  return mul_scalar(total, static_cast<T>(1.0 / std::max(1.0, planted_steps)));
}

template TensorF foot_contact_loss(const TensorF&, const FeatureNormalization&, double, double);
template TensorD foot_contact_loss(const TensorD&, const FeatureNormalization&, double, double);

}  // namespace motion
