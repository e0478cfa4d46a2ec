#include "core/ops/loss.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/autograd/node.h"
#include "core/ops/activation.h"
#include "core/ops/elementwise.h"
#include "core/ops/reduction.h"

namespace motion {

template <typename T>
Tensor<T> softmax(const Tensor<T>& x) {
  if (x.dim() < 1) throw std::invalid_argument("softmax of a scalar");
  const int64_t k = x.size(-1), rows = x.numel() / std::max<int64_t>(1, k);
  Tensor<T> y = Tensor<T>::empty(x.shape());
  const T* px = x.data();
  T* py = y.data();
  for (int64_t r = 0; r < rows; ++r) {
    const T* in = px + r * k;
    T* out = py + r * k;
    const T m = *std::max_element(in, in + k);
    T total = 0;
    for (int64_t j = 0; j < k; ++j) total += (out[j] = std::exp(in[j] - m));
    for (int64_t j = 0; j < k; ++j) out[j] /= total;
  }
  return record(y, "softmax", {x}, [x](const Tensor<T>& g, const std::vector<bool>&) {
    const Tensor<T> s = softmax(x);
    return std::vector<Tensor<T>>{mul(s, sub(g, sum_dims(mul(g, s), {-1}, true)))};
  });
}

template <typename T>
Tensor<T> cross_entropy(const Tensor<T>& logits, const std::vector<int64_t>& labels) {
  if (logits.dim() != 2) {
    throw std::invalid_argument("cross_entropy needs logits (N, K), got " + shape_to_string(logits.shape()));
  }
  const int64_t n = logits.size(0), k = logits.size(1);
  if (static_cast<int64_t>(labels.size()) != n) {
    throw std::invalid_argument("cross_entropy: " + std::to_string(labels.size()) + " labels for " + std::to_string(n) +
                                " rows");
  }
  if (n == 0) throw std::invalid_argument("cross_entropy of an empty batch");
  Tensor<T> onehot = Tensor<T>::zeros({n, k});
  const T* pz = logits.data();
  T total = 0;
  for (int64_t i = 0; i < n; ++i) {
    const int64_t label = labels[static_cast<std::size_t>(i)];
    if (label < 0 || label >= k) {
      throw std::out_of_range("cross_entropy: label " + std::to_string(label) + " outside [0, " + std::to_string(k) +
                              ")");
    }
    const T* z = pz + i * k;
    const T m = *std::max_element(z, z + k);
    T s = 0;
    for (int64_t j = 0; j < k; ++j) s += std::exp(z[j] - m);
    total += m + std::log(s) - z[label];
    onehot.data()[i * k + label] = T(1);
  }
  Tensor<T> loss = Tensor<T>::scalar(total / static_cast<T>(n));
  return record(loss, "cross_entropy", {logits}, [logits, onehot, n](const Tensor<T>& g, const std::vector<bool>&) {
    const Tensor<T> d = mul_scalar(sub(softmax(logits), onehot), T(1) / static_cast<T>(n));
    return std::vector<Tensor<T>>{mul(d, g)};
  });
}

template <typename T>
Tensor<T> bce_with_logits(const Tensor<T>& logits, const Tensor<T>& targets) {
  if (logits.shape() != targets.shape()) {
    throw std::invalid_argument("bce_with_logits: logits " + shape_to_string(logits.shape()) + " and targets " +
                                shape_to_string(targets.shape()) + " differ");
  }
  const int64_t n = logits.numel();
  if (n == 0) throw std::invalid_argument("bce_with_logits of an empty batch");
  const T* z = logits.data();
  const T* y = targets.data();
  T total = 0;
  for (int64_t i = 0; i < n; ++i) {
    total += std::max(z[i], T(0)) - z[i] * y[i] + std::log1p(std::exp(-std::abs(z[i])));
  }
  Tensor<T> loss = Tensor<T>::scalar(total / static_cast<T>(n));
  return record(loss, "bce_with_logits", {logits, targets},
                [logits, targets, n](const Tensor<T>& g, const std::vector<bool>& needs) {
                  const T inv_n = T(1) / static_cast<T>(n);
                  std::vector<Tensor<T>> out(2);
                  if (needs[0]) out[0] = mul(mul_scalar(sub(sigmoid(logits), targets), inv_n), g);
                  if (needs[1]) out[1] = mul(mul_scalar(logits, -inv_n), g);
                  return out;
                });
}

template <typename T>
std::vector<int64_t> predicted_classes(const Tensor<T>& logits) {
  if (logits.dim() != 2) {
    throw std::invalid_argument("predicted_classes needs logits (N, K), got " + shape_to_string(logits.shape()));
  }
  const int64_t n = logits.size(0), k = logits.size(1);
  if (k == 0) throw std::invalid_argument("predicted_classes of logits with no classes");
  std::vector<int64_t> classes;
  classes.reserve(static_cast<std::size_t>(n));
  for (int64_t i = 0; i < n; ++i) {
    const T* row = logits.data() + i * k;
    classes.push_back(std::max_element(row, row + k) - row);
  }
  return classes;
}

template TensorF softmax(const TensorF&);
template TensorD softmax(const TensorD&);
template TensorF cross_entropy(const TensorF&, const std::vector<int64_t>&);
template TensorD cross_entropy(const TensorD&, const std::vector<int64_t>&);
template TensorF bce_with_logits(const TensorF&, const TensorF&);
template TensorD bce_with_logits(const TensorD&, const TensorD&);
template std::vector<int64_t> predicted_classes(const TensorF&);
template std::vector<int64_t> predicted_classes(const TensorD&);

}  // namespace motion
