// PyTorch's default initialisations, so training starts where the reference does.
//
// kaiming_uniform(a = sqrt(5)) as nn.Linear / nn.Conv1d use it:
//   gain = sqrt(2 / (1 + a^2)) = sqrt(1/3),  bound = gain * sqrt(3 / fan_in) = 1 / sqrt(fan_in)
// and their bias: U(-1/sqrt(fan_in), 1/sqrt(fan_in)). nn.LSTM: every tensor
// U(-1/sqrt(hidden), 1/sqrt(hidden)).
#pragma once

#include "core/nn/module.h"

namespace motion {

template <typename T>
Tensor<T> uniform_tensor(const Shape& shape, T low, T high, Rng& rng);

// weight of shape (out, in, ...): fan_in = in * prod(kernel dims)
template <typename T>
Tensor<T> kaiming_uniform_default(const Shape& shape, Rng& rng);

}  // namespace motion
