#include "core/ops/reduction.h"

#include <stdexcept>

#include "core/autograd/node.h"
#include "core/ops/broadcast.h"
#include "core/ops/elementwise.h"
#include "core/ops/shape_ops.h"

namespace motion {

template <typename T>
Tensor<T> sum(const Tensor<T>& x) {
  Tensor<T> y = Tensor<T>::scalar(x.vec().sum());
  const Shape shape = x.shape();
  return record(y, "sum", {x}, [shape](const Tensor<T>& g, const std::vector<bool>&) {
    return std::vector<Tensor<T>>{broadcast_to(g, shape)};
  });
}

template <typename T>
Tensor<T> mean(const Tensor<T>& x) {
  if (x.numel() == 0) throw std::invalid_argument("mean of an empty tensor");
  return mul_scalar(sum(x), T(1) / static_cast<T>(x.numel()));
}

template <typename T>
Tensor<T> sum_dims(const Tensor<T>& x, const std::vector<int64_t>& dims, bool keepdim) {
  Shape kept = x.shape();
  std::vector<bool> reduced(kept.size(), false);
  for (int64_t d : dims) {
    const int64_t i = d < 0 ? d + x.dim() : d;
    if (i < 0 || i >= x.dim()) {
      throw std::out_of_range("sum over dimension " + std::to_string(d) + " of shape " + shape_to_string(x.shape()));
    }
    reduced[static_cast<std::size_t>(i)] = true;
    kept[static_cast<std::size_t>(i)] = 1;
  }
  Tensor<T> y = sum_to_shape(x, kept);
  if (keepdim) return y;
  Shape squeezed;
  for (std::size_t i = 0; i < kept.size(); ++i) {
    if (!reduced[i]) squeezed.push_back(kept[i]);
  }
  return reshape(y, squeezed);
}

template <typename T>
Tensor<T> mean_dims(const Tensor<T>& x, const std::vector<int64_t>& dims, bool keepdim) {
  const Tensor<T> s = sum_dims(x, dims, keepdim);
  if (s.numel() == 0) throw std::invalid_argument("mean of an empty tensor");
  return mul_scalar(s, static_cast<T>(s.numel()) / static_cast<T>(x.numel()));
}

template TensorF sum(const TensorF&);
template TensorD sum(const TensorD&);
template TensorF mean(const TensorF&);
template TensorD mean(const TensorD&);
template TensorF sum_dims(const TensorF&, const std::vector<int64_t>&, bool);
template TensorD sum_dims(const TensorD&, const std::vector<int64_t>&, bool);
template TensorF mean_dims(const TensorF&, const std::vector<int64_t>&, bool);
template TensorD mean_dims(const TensorD&, const std::vector<int64_t>&, bool);

}  // namespace motion
