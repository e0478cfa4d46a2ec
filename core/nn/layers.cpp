#include "core/nn/layers.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/nn/init.h"
#include "core/ops/activation.h"
#include "core/ops/elementwise.h"
#include "core/ops/gemm_invariant.h"
#include "core/ops/matmul.h"
#include "core/ops/polyphase_conv1d.h"
#include "core/ops/shape_ops.h"

namespace motion {

template <typename T>
Linear<T>::Linear(int64_t in_features, int64_t out_features, Rng& rng, bool with_bias) {
  weight = this->register_parameter("weight", kaiming_uniform_default<T>({out_features, in_features}, rng));
  if (with_bias) {
    const T bound = T(1) / std::sqrt(static_cast<T>(in_features));
    bias = this->register_parameter("bias", uniform_tensor<T>({out_features}, -bound, bound, rng));
  }
}

template <typename T>
Tensor<T> Linear<T>::forward(const Tensor<T>& x) const {
  return linear(x, weight, bias);
}

template <typename T>
Conv1d<T>::Conv1d(int64_t in_channels, int64_t out_channels, int64_t kernel, Conv1dOptions opts, Rng& rng)
    : options(opts) {
  weight = this->register_parameter("weight", kaiming_uniform_default<T>({out_channels, in_channels, kernel}, rng));
  const T bound = T(1) / std::sqrt(static_cast<T>(in_channels * kernel));
  bias = this->register_parameter("bias", uniform_tensor<T>({out_channels}, -bound, bound, rng));
}

// Over an input upsampled x2 at stride 1 the polyphase form (polyphase_conv1d.h)
// does 3/5 of the multiply-adds for the generator's kernels, and pays a pass
// over the weights for it: it runs from kPolyphaseMinColumns columns (batch x
// input length) on, where the saved products outweigh that pass, at any
// thread count (docs/benchmarks.md). Inside a BatchInvariantGemm (served
// requests and generation) the direct form keeps the values served so far,
// bit for bit.
constexpr int64_t kPolyphaseMinColumns = 64;

template <typename T>
Tensor<T> Conv1d<T>::forward(const Tensor<T>& x) const {
  const bool polyphase = options.upsample == 2 && options.stride == 1 && options.dilation == 1 && x.dim() == 3 &&
                         x.size(0) * x.size(2) >= kPolyphaseMinColumns && !batch_invariant_gemm_active() &&
                         polyphase_fits(weight.size(2), options.padding, x.size(2));
  const Tensor<T> y = polyphase ? conv1d_upsampled2(x, weight, options.padding) : conv1d(x, weight, options);
  return add(y, reshape(bias, {1, bias.numel(), 1}));
}

template <typename T>
BatchNorm1d<T>::BatchNorm1d(int64_t channels, T momentum, T eps) {
  weight = this->register_parameter("weight", Tensor<T>::ones({channels}));
  bias = this->register_parameter("bias", Tensor<T>::zeros({channels}));
  state.running_mean = this->register_buffer("running_mean", Tensor<T>::zeros({channels}));
  state.running_var = this->register_buffer("running_var", Tensor<T>::ones({channels}));
  state.momentum = momentum;
  state.eps = eps;
}

template <typename T>
Tensor<T> BatchNorm1d<T>::forward(const Tensor<T>& x) {
  return batch_norm1d(x, weight, bias, state, this->training());
}

template <typename T>
Lstm<T>::Lstm(int64_t input, int64_t hidden, Rng& rng) : input_size(input), hidden_size(hidden) {
  const T bound = T(1) / std::sqrt(static_cast<T>(hidden));
  weight_ih = this->register_parameter("weight_ih_l0", uniform_tensor<T>({4 * hidden, input}, -bound, bound, rng));
  weight_hh = this->register_parameter("weight_hh_l0", uniform_tensor<T>({4 * hidden, hidden}, -bound, bound, rng));
  bias_ih = this->register_parameter("bias_ih_l0", uniform_tensor<T>({4 * hidden}, -bound, bound, rng));
  bias_hh = this->register_parameter("bias_hh_l0", uniform_tensor<T>({4 * hidden}, -bound, bound, rng));
}

template <typename T>
typename Lstm<T>::Output Lstm<T>::forward(const Tensor<T>& x) const {
  if (x.dim() != 3 || x.size(2) != input_size) {
    throw std::invalid_argument("Lstm expects (B, T, " + std::to_string(input_size) + "), got " +
                                shape_to_string(x.shape()));
  }
  const int64_t batch = x.size(0), steps = x.size(1), hidden = hidden_size;
  // The input projection of all steps at once: (B*T, 4H).
  const Tensor<T> projected =
      reshape(linear(reshape(x, {batch * steps, input_size}), weight_ih, bias_ih), {batch, steps, 4 * hidden});
  Tensor<T> h = Tensor<T>::zeros({batch, hidden});
  Tensor<T> c = Tensor<T>::zeros({batch, hidden});
  std::vector<Tensor<T>> outputs;
  outputs.reserve(static_cast<std::size_t>(steps));
  for (int64_t t = 0; t < steps; ++t) {
    const Tensor<T> gates = add(reshape(slice(projected, 1, t, 1), {batch, 4 * hidden}), linear(h, weight_hh, bias_hh));
    const Tensor<T> i = sigmoid(slice(gates, 1, 0, hidden));
    const Tensor<T> f = sigmoid(slice(gates, 1, hidden, hidden));
    const Tensor<T> g = tanh(slice(gates, 1, 2 * hidden, hidden));
    const Tensor<T> o = sigmoid(slice(gates, 1, 3 * hidden, hidden));
    c = add(mul(f, c), mul(i, g));
    h = mul(o, tanh(c));
    outputs.push_back(reshape(h, {batch, 1, hidden}));
  }
  return {concat(outputs, 1), h, c};
}

template class Linear<float>;
template class Linear<double>;
template class Conv1d<float>;
template class Conv1d<double>;
template class BatchNorm1d<float>;
template class BatchNorm1d<double>;
template class Lstm<float>;
template class Lstm<double>;

}  // namespace motion
