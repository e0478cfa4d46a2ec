#include "core/nn/init.h"

#include <cmath>
#include <stdexcept>

namespace motion {

template <typename T>
Tensor<T> uniform_tensor(const Shape& shape, T low, T high, Rng& rng) {
  Tensor<T> t = Tensor<T>::empty(shape);
  std::uniform_real_distribution<double> uniform(static_cast<double>(low), static_cast<double>(high));
  for (int64_t i = 0; i < t.numel(); ++i) t.data()[i] = static_cast<T>(uniform(rng));
  return t;
}

template <typename T>
Tensor<T> kaiming_uniform_default(const Shape& shape, Rng& rng) {
  if (shape.size() < 2) throw std::invalid_argument("kaiming_uniform needs a weight of rank >= 2");
  const int64_t fan_in = shape_numel(shape) / shape[0];
  const T bound = T(1) / std::sqrt(static_cast<T>(fan_in));
  return uniform_tensor<T>(shape, -bound, bound, rng);
}

template TensorF uniform_tensor(const Shape&, float, float, Rng&);
template TensorD uniform_tensor(const Shape&, double, double, Rng&);
template TensorF kaiming_uniform_default(const Shape&, Rng&);
template TensorD kaiming_uniform_default(const Shape&, Rng&);

}  // namespace motion
