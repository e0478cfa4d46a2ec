// The layers the reference networks are built from.
#pragma once

#include "core/nn/module.h"
#include "core/ops/conv1d.h"
#include "core/ops/normalization.h"

namespace motion {

// y = x W^T + b; W (out, in), b (out). Parameters "weight", "bias".
template <typename T>
class Linear : public Module<T> {
 public:
  Linear(int64_t in_features, int64_t out_features, Rng& rng, bool bias = true);
  Tensor<T> forward(const Tensor<T>& x) const;
  Tensor<T> weight, bias;
};

// y = conv1d(x, W) + b over (B, C, T); W (out, in, K). Parameters "weight", "bias".
// Over an input upsampled x2 at stride 1 and dilation 1, outside a
// BatchInvariantGemm, on one worker thread and with batch x input length of 64 or more, forward
// takes the polyphase form (polyphase_conv1d.h): the same values up to
// rounding, with fewer multiply-adds.
template <typename T>
class Conv1d : public Module<T> {
 public:
  Conv1d(int64_t in_channels, int64_t out_channels, int64_t kernel, Conv1dOptions options, Rng& rng);
  Tensor<T> forward(const Tensor<T>& x) const;
  Tensor<T> weight, bias;
  Conv1dOptions options;
};

// Batch norm over (B, C, T) or (B, C). Parameters "weight" (gamma), "bias"
// (beta); buffers "running_mean", "running_var".
template <typename T>
class BatchNorm1d : public Module<T> {
 public:
  explicit BatchNorm1d(int64_t channels, T momentum = T(0.1), T eps = T(1e-5));
  Tensor<T> forward(const Tensor<T>& x);
  Tensor<T> weight, bias;
  BatchNormState<T> state;
};

// Single-layer LSTM over (B, T, in), zero initial state, PyTorch's gate order
// i, f, g, o and parameter names weight_ih_l0, weight_hh_l0, bias_ih_l0, bias_hh_l0:
//   gates = x_t W_ih^T + b_ih + h W_hh^T + b_hh
//   c' = sigmoid(f) * c + sigmoid(i) * tanh(g),   h' = sigmoid(o) * tanh(c')
template <typename T>
class Lstm : public Module<T> {
 public:
  Lstm(int64_t input_size, int64_t hidden_size, Rng& rng);
  struct Output {
    Tensor<T> sequence;  // (B, T, H): h at every step
    Tensor<T> h, c;      // (B, H): final state
  };
  Output forward(const Tensor<T>& x) const;
  int64_t input_size, hidden_size;
  Tensor<T> weight_ih, weight_hh, bias_ih, bias_hh;
};

}  // namespace motion
