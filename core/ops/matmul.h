// Matrix product of 2-D tensors: C = op(A) op(B), op = identity or transpose.
//
// Jacobians for C = op(A) op(B) with upstream G:
//   d op(A) = G op(B)^T,  d op(B) = op(A)^T G, i.e.
//   dA = matmul(G, B, false, !tb)       if !ta;   dA = matmul(B, G, tb, true)   if ta
//   dB = matmul(A, G, !ta, false)       if !tb;   dB = matmul(G, A, true, ta)   if tb
// Rows of C are split over the engine's threads.
#pragma once

#include "core/tensor/tensor.h"

namespace motion {

template <typename T>
Tensor<T> matmul(const Tensor<T>& a, const Tensor<T>& b, bool transpose_a = false, bool transpose_b = false);

// y = x w^T + b for x (N, in), w (out, in), b (out) (PyTorch's F.linear).
// b may be undefined (no bias).
template <typename T>
Tensor<T> linear(const Tensor<T>& x, const Tensor<T>& w, const Tensor<T>& b);

}  // namespace motion
