// Reductions.
//   sum(x) = sum_i x_i (shape {}),  backward: broadcast_to(g, x.shape)
//   mean(x) = sum(x) / n
//   sum_dims(x, dims, keepdim): sum over the listed dimensions (sum_to_shape)
#pragma once

#include <vector>

#include "core/tensor/tensor.h"

namespace motion {

template <typename T>
Tensor<T> sum(const Tensor<T>& x);
template <typename T>
Tensor<T> mean(const Tensor<T>& x);
// Sum over `dims` (negative counts from the end); keepdim keeps them as size 1.
template <typename T>
Tensor<T> sum_dims(const Tensor<T>& x, const std::vector<int64_t>& dims, bool keepdim);
template <typename T>
Tensor<T> mean_dims(const Tensor<T>& x, const std::vector<int64_t>& dims, bool keepdim);

}  // namespace motion
