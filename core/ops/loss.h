// Softmax and the classification losses.
//
//   softmax(x) over the last axis; backward: s * (g - sum(g * s, last, keepdim))
//   cross_entropy(logits (N, K), labels) = mean_i [logsumexp(z_i) - z_i,label_i]
//       backward: g * (softmax(z) - onehot(labels)) / N
//   bce_with_logits(z, y) = mean(max(z,0) - z y + log(1 + exp(-|z|)))
//       backward: dz = g * (sigmoid(z) - y) / n,  dy = g * (-z) / n
// Each backward uses differentiable ops (softmax, sigmoid), so the losses
// have exact second derivatives.
//   predicted_classes(logits (N, K)): the index of each row's largest logit
//       (the first on ties), the class a cross_entropy model predicts; an
//       index, not a tensor, so it has no gradient.
#pragma once

#include <vector>

#include "core/tensor/tensor.h"

namespace motion {

template <typename T>
Tensor<T> softmax(const Tensor<T>& x);

template <typename T>
Tensor<T> cross_entropy(const Tensor<T>& logits, const std::vector<int64_t>& labels);

template <typename T>
Tensor<T> bce_with_logits(const Tensor<T>& logits, const Tensor<T>& targets);

template <typename T>
std::vector<int64_t> predicted_classes(const Tensor<T>& logits);

}  // namespace motion
