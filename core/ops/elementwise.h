// Elementwise arithmetic with NumPy broadcasting, and unary math.
//
// Jacobians (g = upstream gradient, sum_to = sum_to_shape to the input's shape):
//   add:  da = sum_to(g)            db = sum_to(g)
//   sub:  da = sum_to(g)            db = sum_to(-g)
//   mul:  da = sum_to(g * b)        db = sum_to(g * a)
//   div:  da = sum_to(g / b)        db = sum_to(-g * a / b^2)
//   square: g * 2x    sqrt: g / (2 sqrt x)    exp: g * exp x    log: g / x
// Every backward is written with these same ops, so it is differentiable.
#pragma once

#include "core/tensor/tensor.h"

namespace motion {

template <typename T>
Tensor<T> add(const Tensor<T>& a, const Tensor<T>& b);
template <typename T>
Tensor<T> sub(const Tensor<T>& a, const Tensor<T>& b);
template <typename T>
Tensor<T> mul(const Tensor<T>& a, const Tensor<T>& b);
template <typename T>
Tensor<T> div(const Tensor<T>& a, const Tensor<T>& b);

template <typename T>
Tensor<T> add_scalar(const Tensor<T>& x, T s);
template <typename T>
Tensor<T> mul_scalar(const Tensor<T>& x, T s);
template <typename T>
Tensor<T> neg(const Tensor<T>& x);

template <typename T>
Tensor<T> square(const Tensor<T>& x);
template <typename T>
Tensor<T> sqrt(const Tensor<T>& x);
template <typename T>
Tensor<T> exp(const Tensor<T>& x);
template <typename T>
Tensor<T> log(const Tensor<T>& x);

// y = x * mask with a constant mask of x's shape (no gradient flows to mask).
template <typename T>
Tensor<T> mul_constant(const Tensor<T>& x, const Tensor<T>& mask);

template <typename T>
Tensor<T> operator+(const Tensor<T>& a, const Tensor<T>& b) {
  return add(a, b);
}
template <typename T>
Tensor<T> operator-(const Tensor<T>& a, const Tensor<T>& b) {
  return sub(a, b);
}
template <typename T>
Tensor<T> operator*(const Tensor<T>& a, const Tensor<T>& b) {
  return mul(a, b);
}
template <typename T>
Tensor<T> operator/(const Tensor<T>& a, const Tensor<T>& b) {
  return div(a, b);
}

}  // namespace motion
