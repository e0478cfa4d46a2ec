// 1-D convolution over (B, C, T) with weights (C_out, C_in, K), as PyTorch's
// F.conv1d without bias (add the bias with add(y, reshape(b, {1, C, 1}))).
//
//   y[b,o,t] = sum_{c,k} w[o,c,k] x[b,c, t*s + k*d - p]       (0 outside the input)
//   T_out    = (T + 2p - d(K-1) - 1) / s + 1
//
// The two gradients are ops of their own so that they can be differentiated
// again (the WGAN-GP penalty differentiates a gradient):
//   conv1d_backward_input(gy, w, T):   gx[b,c,i] = sum_{o,k,t: t*s+k*d-p=i} w[o,c,k] gy[b,o,t]
//                                      (the transposed convolution)
//   conv1d_backward_weight(x, gy, K):  gw[o,c,k] = sum_{b,t} gy[b,o,t] x[b,c,t*s+k*d-p]
// All three are (bi)linear, and their adjoints close over the same set:
//   conv1d:                 dx = backward_input(g, w)      dw = backward_weight(x, g)
//   backward_input(gy, w):  dgy = conv1d(G, w)             dw = backward_weight(G, gy)
//   backward_weight(x, gy): dx = backward_input(gy, G)     dgy = conv1d(x, G)
// Each is computed as one GEMM over an im2col matrix (C_in*K, B*T_out).
#pragma once

#include "core/tensor/tensor.h"

namespace motion {

// upsample > 1 repeats each input step that many times first (nearest):
// conv1d(x, w, {.., upsample = f}) = conv1d(upsample_nearest1d(x, f), w)
// without the upsampled copy; T above is then f times x's length, and the
// input gradient is folded back onto x's own length.
struct Conv1dOptions {
  int64_t stride = 1;
  int64_t padding = 0;
  int64_t dilation = 1;
  int64_t upsample = 1;
};

int64_t conv1d_output_length(int64_t input_length, int64_t kernel, const Conv1dOptions& options);

template <typename T>
Tensor<T> conv1d(const Tensor<T>& x, const Tensor<T>& w, const Conv1dOptions& options);

template <typename T>
Tensor<T> conv1d_backward_input(const Tensor<T>& grad_y, const Tensor<T>& w, int64_t input_length,
                                const Conv1dOptions& options);

template <typename T>
Tensor<T> conv1d_backward_weight(const Tensor<T>& x, const Tensor<T>& grad_y, int64_t kernel,
                                 const Conv1dOptions& options);

}  // namespace motion
