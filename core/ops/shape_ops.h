// Ops that move values without arithmetic.
//
// All of them are built on one linear pair over flat indices:
//   gather(x, idx, shape):       y[i] = x[idx[i]]
//   scatter_add(g, idx, shape):  y[idx[i]] += g[i]
// Each is the other's adjoint, so gather's backward is a scatter_add and
// scatter_add's backward is a gather; both are differentiable to any order.
#pragma once

#include <memory>
#include <vector>

#include "core/tensor/tensor.h"

namespace motion {

using FlatIndex = std::shared_ptr<const std::vector<int64_t>>;

template <typename T>
Tensor<T> gather(const Tensor<T>& x, FlatIndex index, const Shape& shape);
template <typename T>
Tensor<T> scatter_add(const Tensor<T>& g, FlatIndex index, const Shape& shape);

// Same values, new shape (a view; numel must match). One dimension may be -1.
template <typename T>
Tensor<T> reshape(const Tensor<T>& x, Shape shape);

// Swaps two dimensions.
template <typename T>
Tensor<T> transpose(const Tensor<T>& x, int64_t dim0, int64_t dim1);

// Elements [start, start + length) along `dim`.
template <typename T>
Tensor<T> slice(const Tensor<T>& x, int64_t dim, int64_t start, int64_t length);

// Picks (and may repeat or reorder) entries along `dim`, e.g. channels.
template <typename T>
Tensor<T> index_select(const Tensor<T>& x, int64_t dim, const std::vector<int64_t>& indices);

// Joins tensors along `dim`; the other dimensions must agree.
template <typename T>
Tensor<T> concat(const std::vector<Tensor<T>>& parts, int64_t dim);

}  // namespace motion
