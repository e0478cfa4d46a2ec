// Inverted dropout: y = x * m / (1 - p), m_i ~ Bernoulli(1 - p), drawn from
// `rng` (so a seeded generator gives the same mask). Backward: g * m / (1 - p).
// Outside training (or p == 0) it is the identity.
#pragma once

#include <random>

#include "core/tensor/tensor.h"

namespace motion {

template <typename T>
Tensor<T> dropout(const Tensor<T>& x, T p, bool training, std::mt19937_64& rng);

}  // namespace motion
