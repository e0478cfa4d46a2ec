#include "core/ops/elementwise.h"

#include <cmath>
#include <stdexcept>

#include "core/autograd/node.h"
#include "core/ops/broadcast.h"
#include "core/ops/broadcast_index.h"
#include "core/parallel/thread_pool.h"

namespace motion {
namespace {

// out = f(a, b) with broadcasting; fast paths for equal shapes and scalars.
template <typename T, typename F>
Tensor<T> broadcast_binary(const Tensor<T>& a, const Tensor<T>& b, F f) {
  if (a.shape() == b.shape()) {
    Tensor<T> out = Tensor<T>::empty(a.shape());
    const T* pa = a.data();
    const T* pb = b.data();
    T* po = out.data();
    parallel_for_elements(out.numel(), [pa, pb, po, f](int64_t begin, int64_t end) {
      const F op = f;  // a local the loop's stores cannot alias, so it vectorises
      for (int64_t i = begin; i < end; ++i) po[i] = op(pa[i], pb[i]);
    });
    return out;
  }
  const Shape shape = broadcast_shapes(a.shape(), b.shape());
  Tensor<T> out = Tensor<T>::empty(shape);
  T* po = out.data();
  const T* pa = a.data();
  const T* pb = b.data();
  const int64_t n = out.numel();
  if (b.numel() == 1 && a.shape() == shape) {
    const T vb = pb[0];
    parallel_for_elements(n, [pa, vb, po, f](int64_t begin, int64_t end) {
      const F op = f;
      const T b = vb;
      for (int64_t i = begin; i < end; ++i) po[i] = op(pa[i], b);
    });
    return out;
  }
  if (a.shape() == shape && is_channel_vector(shape, b.shape())) {  // a bias: rows of one value each
    const int64_t channels = shape[1], length = shape[2];
    parallel_for_elements(
        shape[0] * channels,
        [pa, pb, po, f, channels, length](int64_t begin, int64_t end) {
          const F op = f;
          for (int64_t row = begin; row < end; ++row) {
            const T v = pb[row % channels];
            for (int64_t t = row * length; t < (row + 1) * length; ++t) po[t] = op(pa[t], v);
          }
        },
        length);
    return out;
  }
  if (a.shape() == shape) {  // only b broadcast: one pass
    for_each_broadcast(shape, b.shape(), [&](int64_t o, int64_t i) { po[o] = f(pa[o], pb[i]); });
    return out;
  }
  if (b.shape() == shape) {
    for_each_broadcast(shape, a.shape(), [&](int64_t o, int64_t i) { po[o] = f(pa[i], pb[o]); });
    return out;
  }
  // Broadcast a and b into the output index space.
  std::vector<int64_t> index_a(static_cast<std::size_t>(n));
  for_each_broadcast(shape, a.shape(), [&](int64_t o, int64_t i) { index_a[static_cast<std::size_t>(o)] = i; });
  for_each_broadcast(shape, b.shape(),
                     [&](int64_t o, int64_t i) { po[o] = f(pa[index_a[static_cast<std::size_t>(o)]], pb[i]); });
  return out;
}

template <typename T, typename F>
Tensor<T> unary(const Tensor<T>& x, F f) {
  Tensor<T> out = Tensor<T>::empty(x.shape());
  const T* px = x.data();
  T* po = out.data();
  parallel_for_elements(x.numel(), [px, po, f](int64_t begin, int64_t end) {
    const F op = f;  // a local the loop's stores cannot alias, so it vectorises
    for (int64_t i = begin; i < end; ++i) po[i] = op(px[i]);
  });
  return out;
}

template <typename T>
using Grads = std::vector<Tensor<T>>;

}  // namespace

template <typename T>
Tensor<T> add(const Tensor<T>& a, const Tensor<T>& b) {
  Tensor<T> y = broadcast_binary(a, b, [](T u, T v) { return u + v; });
  const Shape sa = a.shape(), sb = b.shape();
  return record(y, "add", {a, b}, [sa, sb](const Tensor<T>& g, const std::vector<bool>& needs) {
    Grads<T> out(2);
    if (needs[0]) out[0] = sum_to_shape(g, sa);
    if (needs[1]) out[1] = sum_to_shape(g, sb);
    return out;
  });
}

template <typename T>
Tensor<T> sub(const Tensor<T>& a, const Tensor<T>& b) {
  Tensor<T> y = broadcast_binary(a, b, [](T u, T v) { return u - v; });
  const Shape sa = a.shape(), sb = b.shape();
  return record(y, "sub", {a, b}, [sa, sb](const Tensor<T>& g, const std::vector<bool>& needs) {
    Grads<T> out(2);
    if (needs[0]) out[0] = sum_to_shape(g, sa);
    if (needs[1]) out[1] = sum_to_shape(neg(g), sb);
    return out;
  });
}

template <typename T>
Tensor<T> mul(const Tensor<T>& a, const Tensor<T>& b) {
  Tensor<T> y = broadcast_binary(a, b, [](T u, T v) { return u * v; });
  return record(y, "mul", {a, b}, [a, b](const Tensor<T>& g, const std::vector<bool>& needs) {
    Grads<T> out(2);
    if (needs[0]) out[0] = sum_to_shape(mul(g, b), a.shape());
    if (needs[1]) out[1] = sum_to_shape(mul(g, a), b.shape());
    return out;
  });
}

template <typename T>
Tensor<T> div(const Tensor<T>& a, const Tensor<T>& b) {
  Tensor<T> y = broadcast_binary(a, b, [](T u, T v) { return u / v; });
  return record(y, "div", {a, b}, [a, b](const Tensor<T>& g, const std::vector<bool>& needs) {
    Grads<T> out(2);
    if (needs[0]) out[0] = sum_to_shape(div(g, b), a.shape());
    if (needs[1]) out[1] = sum_to_shape(neg(div(mul(g, a), square(b))), b.shape());
    return out;
  });
}

template <typename T>
Tensor<T> add_scalar(const Tensor<T>& x, T s) {
  Tensor<T> y = unary(x, [s](T v) { return v + s; });
  return record(y, "add_scalar", {x}, [](const Tensor<T>& g, const std::vector<bool>&) { return Grads<T>{g}; });
}

template <typename T>
Tensor<T> mul_scalar(const Tensor<T>& x, T s) {
  Tensor<T> y = unary(x, [s](T v) { return v * s; });
  return record(y, "mul_scalar", {x},
                [s](const Tensor<T>& g, const std::vector<bool>&) { return Grads<T>{mul_scalar(g, s)}; });
}

template <typename T>
Tensor<T> neg(const Tensor<T>& x) {
  return mul_scalar(x, T(-1));
}

template <typename T>
Tensor<T> square(const Tensor<T>& x) {
  Tensor<T> y = unary(x, [](T v) { return v * v; });
  return record(y, "square", {x},
                [x](const Tensor<T>& g, const std::vector<bool>&) { return Grads<T>{mul(g, mul_scalar(x, T(2)))}; });
}

template <typename T>
Tensor<T> sqrt(const Tensor<T>& x) {
  Tensor<T> y = unary(x, [](T v) { return std::sqrt(v); });
  return record(y, "sqrt", {x}, [x](const Tensor<T>& g, const std::vector<bool>&) {
    // d sqrt(x) = 1 / (2 sqrt(x)); sqrt(x) is recomputed so the rule stays differentiable.
    return Grads<T>{div(mul_scalar(g, T(0.5)), sqrt(x))};
  });
}

template <typename T>
Tensor<T> exp(const Tensor<T>& x) {
  Tensor<T> y = unary(x, [](T v) { return std::exp(v); });
  return record(y, "exp", {x}, [x](const Tensor<T>& g, const std::vector<bool>&) { return Grads<T>{mul(g, exp(x))}; });
}

template <typename T>
Tensor<T> log(const Tensor<T>& x) {
  Tensor<T> y = unary(x, [](T v) { return std::log(v); });
  return record(y, "log", {x}, [x](const Tensor<T>& g, const std::vector<bool>&) { return Grads<T>{div(g, x)}; });
}

template <typename T>
Tensor<T> mul_constant(const Tensor<T>& x, const Tensor<T>& mask) {
  if (x.shape() != mask.shape()) {
    throw std::invalid_argument("mul_constant: mask shape " + shape_to_string(mask.shape()) + " differs from " +
                                shape_to_string(x.shape()));
  }
  const Tensor<T> constant = mask.detach();
  Tensor<T> y = broadcast_binary(x, constant, [](T u, T v) { return u * v; });
  return record(y, "mul_constant", {x}, [constant](const Tensor<T>& g, const std::vector<bool>&) {
    return Grads<T>{mul_constant(g, constant)};
  });
}

#define MOTION_INSTANTIATE(T)                                 \
  template Tensor<T> add(const Tensor<T>&, const Tensor<T>&); \
  template Tensor<T> sub(const Tensor<T>&, const Tensor<T>&); \
  template Tensor<T> mul(const Tensor<T>&, const Tensor<T>&); \
  template Tensor<T> div(const Tensor<T>&, const Tensor<T>&); \
  template Tensor<T> add_scalar(const Tensor<T>&, T);         \
  template Tensor<T> mul_scalar(const Tensor<T>&, T);         \
  template Tensor<T> neg(const Tensor<T>&);                   \
  template Tensor<T> square(const Tensor<T>&);                \
  template Tensor<T> sqrt(const Tensor<T>&);                  \
  template Tensor<T> exp(const Tensor<T>&);                   \
  template Tensor<T> log(const Tensor<T>&);                   \
  template Tensor<T> mul_constant(const Tensor<T>&, const Tensor<T>&);
MOTION_INSTANTIATE(float)
MOTION_INSTANTIATE(double)
#undef MOTION_INSTANTIATE

}  // namespace motion
