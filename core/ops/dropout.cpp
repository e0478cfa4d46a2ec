#include "core/ops/dropout.h"

#include <stdexcept>
#include <string>

#include "core/ops/elementwise.h"

namespace motion {

template <typename T>
Tensor<T> dropout(const Tensor<T>& x, T p, bool training, std::mt19937_64& rng) {
  if (!(p >= T(0) && p < T(1)))
    throw std::invalid_argument("dropout probability must be in [0, 1), got " + std::to_string(p));
  if (!training || p == T(0)) return x;
  Tensor<T> mask = Tensor<T>::empty(x.shape());
  const T keep_scale = T(1) / (T(1) - p);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  T* pm = mask.data();
  for (int64_t i = 0; i < mask.numel(); ++i) pm[i] = uniform(rng) < static_cast<double>(p) ? T(0) : keep_scale;
  return mul_constant(x, mask);
}

template TensorF dropout(const TensorF&, float, bool, std::mt19937_64&);
template TensorD dropout(const TensorD&, double, bool, std::mt19937_64&);

}  // namespace motion
