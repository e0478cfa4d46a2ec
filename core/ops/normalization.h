// Norms and batch normalisation, composed from differentiable ops (so their
// first and second derivatives follow from the parts).
//
//   l2_norm_per_sample(x (B, ...)) = sqrt(sum over all but dim 0 of x^2), shape (B)
//   batch_norm1d over (B, C, T) or (B, C), statistics per channel C:
//     training: y = (x - mean) / sqrt(var + eps) * gamma + beta with the batch's
//               mean and biased variance; the running statistics are updated
//               with momentum and the unbiased variance (as PyTorch).
//     eval:     the same with the running statistics.
#pragma once

#include "core/tensor/tensor.h"

namespace motion {

template <typename T>
Tensor<T> l2_norm_per_sample(const Tensor<T>& x);

template <typename T>
struct BatchNormState {
  Tensor<T> running_mean;  // (C)
  Tensor<T> running_var;   // (C)
  T momentum = T(0.1);
  T eps = T(1e-5);
};

// gamma and beta are (C) and may be undefined (no affine transform).
template <typename T>
Tensor<T> batch_norm1d(const Tensor<T>& x, const Tensor<T>& gamma, const Tensor<T>& beta, BatchNormState<T>& state,
                       bool training);

}  // namespace motion
