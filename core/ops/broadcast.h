// NumPy-style broadcasting: shapes are aligned at their trailing dimensions
// and a dimension of 1 stretches to match.
#pragma once

#include "core/tensor/tensor.h"

namespace motion {

// The broadcast shape of a and b; throws std::invalid_argument if they do not broadcast.
Shape broadcast_shapes(const Shape& a, const Shape& b);

// y = x stretched to `shape`.  Jacobian: a copy, so the backward is
// sum_to_shape(g, x.shape).
template <typename T>
Tensor<T> broadcast_to(const Tensor<T>& x, const Shape& shape);

// y = x summed over the dimensions that broadcasting `shape` to x.shape would
// stretch (the adjoint of broadcast_to).  Backward: broadcast_to(g, x.shape).
template <typename T>
Tensor<T> sum_to_shape(const Tensor<T>& x, const Shape& shape);

}  // namespace motion
