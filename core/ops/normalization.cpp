#include "core/ops/normalization.h"

#include <stdexcept>

#include "core/autograd/grad_mode.h"
#include "core/ops/elementwise.h"
#include "core/ops/reduction.h"
#include "core/ops/shape_ops.h"

namespace motion {

template <typename T>
Tensor<T> l2_norm_per_sample(const Tensor<T>& x) {
  if (x.dim() < 1) throw std::invalid_argument("l2_norm_per_sample of a scalar");
  const Tensor<T> flat = reshape(x, {x.size(0), -1});
  return sqrt(sum_dims(square(flat), {1}, false));
}

template <typename T>
Tensor<T> batch_norm1d(const Tensor<T>& x, const Tensor<T>& gamma, const Tensor<T>& beta, BatchNormState<T>& state,
                       bool training) {
  if (x.dim() != 2 && x.dim() != 3) {
    throw std::invalid_argument("batch_norm1d needs (B, C) or (B, C, T), got " + shape_to_string(x.shape()));
  }
  const int64_t channels = x.size(1);
  if (state.running_mean.numel() != channels || state.running_var.numel() != channels) {
    throw std::invalid_argument("batch_norm1d: running statistics do not have " + std::to_string(channels) +
                                " channels");
  }
  const Shape stat_shape = x.dim() == 3 ? Shape{1, channels, 1} : Shape{1, channels};
  const std::vector<int64_t> dims = x.dim() == 3 ? std::vector<int64_t>{0, 2} : std::vector<int64_t>{0};
  Tensor<T> mean_t, var_t;
  if (training) {
    const int64_t count = x.numel() / channels;
    if (count < 2) throw std::invalid_argument("batch_norm1d in training needs more than one value per channel");
    mean_t = mean_dims(x, dims, true);
    const Tensor<T> centred = sub(x, mean_t);
    var_t = mean_dims(square(centred), dims, true);
    NoGradGuard no_grad;
    const T unbias = static_cast<T>(count) / static_cast<T>(count - 1);
    state.running_mean.vec() = (T(1) - state.momentum) * state.running_mean.vec() + state.momentum * mean_t.vec();
    state.running_var.vec() = (T(1) - state.momentum) * state.running_var.vec() + state.momentum * unbias * var_t.vec();
  } else {
    mean_t = state.running_mean.detach().reshape_view(stat_shape);
    var_t = state.running_var.detach().reshape_view(stat_shape);
  }
  Tensor<T> y = div(sub(x, mean_t), sqrt(add_scalar(var_t, state.eps)));
  if (gamma.defined()) y = mul(y, reshape(gamma, stat_shape));
  if (beta.defined()) y = add(y, reshape(beta, stat_shape));
  return y;
}

template TensorF l2_norm_per_sample(const TensorF&);
template TensorD l2_norm_per_sample(const TensorD&);
template TensorF batch_norm1d(const TensorF&, const TensorF&, const TensorF&, BatchNormState<float>&, bool);
template TensorD batch_norm1d(const TensorD&, const TensorD&, const TensorD&, BatchNormState<double>&, bool);

}  // namespace motion
