// Pointwise activations.
//
// Jacobians (g = upstream gradient):
//   relu:        g * [x > 0]                       (mask is a constant)
//   leaky_relu:  g * ([x > 0] + slope [x <= 0])    (mask is a constant)
//   tanh:        g * (1 - tanh(x)^2)
//   sigmoid:     g * s (1 - s),  s = sigmoid(x)
// tanh and sigmoid recompute their value from x with differentiable ops, so
// their second derivatives are exact; relu's is zero almost everywhere.
#pragma once

#include "core/tensor/tensor.h"

namespace motion {

template <typename T>
Tensor<T> relu(const Tensor<T>& x);
template <typename T>
Tensor<T> leaky_relu(const Tensor<T>& x, T negative_slope);
template <typename T>
Tensor<T> tanh(const Tensor<T>& x);
template <typename T>
Tensor<T> sigmoid(const Tensor<T>& x);

}  // namespace motion
