// Max pooling and nearest-neighbour upsampling over the last axis of (B, C, T).
//
// Both are gathers with a constant index (see shape_ops.h):
//   max_pool1d:   y[b,c,t] = x[b,c, argmax_{j in window t} x[b,c,j]]
//                 backward: scatter_add of g to the arg-max positions
//   upsample_nearest1d: y[b,c,t] = x[b,c, t / factor]
//                 backward: sum of g over each group of `factor` outputs
// A tie in a pooling window goes to the first maximum, as in PyTorch.
#pragma once

#include "core/tensor/tensor.h"

namespace motion {

template <typename T>
Tensor<T> max_pool1d(const Tensor<T>& x, int64_t kernel, int64_t stride);

template <typename T>
Tensor<T> upsample_nearest1d(const Tensor<T>& x, int64_t factor);

}  // namespace motion
