#include "core/ops/activation.h"

#include <cmath>

#include "core/autograd/node.h"
#include "core/ops/elementwise.h"
#include "core/parallel/thread_pool.h"

namespace motion {
namespace {

// y = x * mask(x) where mask is piecewise constant: value and gradient share it.
template <typename T>
Tensor<T> masked_linear(const Tensor<T>& x, T slope, const char* name) {
  Tensor<T> mask = Tensor<T>::empty(x.shape());
  Tensor<T> y = Tensor<T>::empty(x.shape());
  const T* px = x.data();
  T* pm = mask.data();
  T* py = y.data();
  parallel_for_elements(x.numel(), [px, pm, py, slope](int64_t begin, int64_t end) {
    const T negative = slope;  // a local the loop's stores cannot alias, so it vectorises
    for (int64_t i = begin; i < end; ++i) {
      pm[i] = px[i] > T(0) ? T(1) : negative;
      py[i] = px[i] * pm[i];
    }
  });
  return record(y, name, {x}, [mask](const Tensor<T>& g, const std::vector<bool>&) {
    return std::vector<Tensor<T>>{mul_constant(g, mask)};
  });
}

}  // namespace

template <typename T>
Tensor<T> relu(const Tensor<T>& x) {
  return masked_linear(x, T(0), "relu");
}

template <typename T>
Tensor<T> leaky_relu(const Tensor<T>& x, T negative_slope) {
  return masked_linear(x, negative_slope, "leaky_relu");
}

template <typename T>
Tensor<T> tanh(const Tensor<T>& x) {
  Tensor<T> y = Tensor<T>::empty(x.shape());
  y.vec() = x.vec().tanh();
  return record(y, "tanh", {x}, [x](const Tensor<T>& g, const std::vector<bool>&) {
    const Tensor<T> t = tanh(x);
    return std::vector<Tensor<T>>{mul(g, add_scalar(neg(square(t)), T(1)))};
  });
}

template <typename T>
Tensor<T> sigmoid(const Tensor<T>& x) {
  Tensor<T> y = Tensor<T>::empty(x.shape());
  const T* px = x.data();
  T* py = y.data();
  const int64_t n = x.numel();
  for (int64_t i = 0; i < n; ++i) {
    // numerically stable in both tails
    py[i] = px[i] >= T(0) ? T(1) / (T(1) + std::exp(-px[i])) : std::exp(px[i]) / (T(1) + std::exp(px[i]));
  }
  return record(y, "sigmoid", {x}, [x](const Tensor<T>& g, const std::vector<bool>&) {
    const Tensor<T> s = sigmoid(x);
    return std::vector<Tensor<T>>{mul(g, mul(s, add_scalar(neg(s), T(1))))};
  });
}

template TensorF relu(const TensorF&);
template TensorD relu(const TensorD&);
template TensorF leaky_relu(const TensorF&, float);
template TensorD leaky_relu(const TensorD&, double);
template TensorF tanh(const TensorF&);
template TensorD tanh(const TensorD&);
template TensorF sigmoid(const TensorF&);
template TensorD sigmoid(const TensorD&);

}  // namespace motion
