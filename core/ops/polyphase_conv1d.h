// A convolution over an input upsampled x2 (nearest), stride 1, dilation 1,
// as one convolution of the input itself:
//
//   conv1d(x, w, {1, p, 1, 2}) = interleave(conv1d(x, polyphase_weights(w, p), {1, p', 1}))
//
// Output step t = 2s + r (phase r = 0, 1) reads the upsampled input at
// t + k - p, that is x at s + floor((r + k - p) / 2): for each phase the K
// taps fall on only K' = floor((K - p) / 2) - floor(-p / 2) + 1 input steps
// (3 for the generator's K = 5, p = 2), and taps on the same step share one
// summed weight. polyphase_weights stacks both phases' summed kernels as
// 2 C_out output channels (C_out, C_in, K) -> (2 C_out, C_in, K'); the one
// convolution with padding p' = -floor(-p / 2) gives every phase's steps,
// and interleave_phases puts phase r of channel o at step 2s + r. The
// products take K' / K of the direct form's multiply-adds per output (3 / 5
// for the generator), the same values up to rounding (the summed weights
// round once more).
//
// polyphase_weights and its adjoint are ops of their own, each the other's
// backward, so the form is differentiable to any order.
#pragma once

#include <cstdint>

#include "core/tensor/tensor.h"

namespace motion {

// Whether the polyphase form covers a kernel of width `kernel` with padding
// `padding` over an input of `source_length` steps: every phase has the
// same number of output steps as the one convolution gives.
bool polyphase_fits(int64_t kernel, int64_t padding, int64_t source_length);

// (C_out, C_in, K) -> (2 C_out, C_in, K'): rows o (phase 0) and C_out + o
// (phase 1), tap j the sum of w[o, c, k] over the k with
// floor((r + k - p) / 2) = j + floor(-p / 2).
template <typename T>
Tensor<T> polyphase_weights(const Tensor<T>& w, int64_t padding);

// The adjoint of polyphase_weights: (2 C_out, C_in, K') -> (C_out, C_in, K),
// each tap the sum of the two phase taps it went into.
template <typename T>
Tensor<T> polyphase_weights_adjoint(const Tensor<T>& g, int64_t kernel, int64_t padding);

// conv1d(x, w, {1, padding, 1, 2}) in the polyphase form. Throws
// std::invalid_argument where polyphase_fits does not hold or the shapes do
// not match (conv1d's errors).
template <typename T>
Tensor<T> conv1d_upsampled2(const Tensor<T>& x, const Tensor<T>& w, int64_t padding);

}  // namespace motion
