#include "core/ops/matmul.h"

#include <stdexcept>

#include "core/autograd/node.h"
#include "core/ops/elementwise.h"
#include "core/ops/gemm.h"
#include "core/ops/shape_ops.h"

namespace motion {

template <typename T>
Tensor<T> matmul(const Tensor<T>& a, const Tensor<T>& b, bool transpose_a, bool transpose_b) {
  if (a.dim() != 2 || b.dim() != 2) {
    throw std::invalid_argument("matmul needs 2-D tensors, got " + shape_to_string(a.shape()) + " and " +
                                shape_to_string(b.shape()));
  }
  const int64_t m = transpose_a ? a.size(1) : a.size(0);
  const int64_t k = transpose_a ? a.size(0) : a.size(1);
  const int64_t k2 = transpose_b ? b.size(1) : b.size(0);
  const int64_t n = transpose_b ? b.size(0) : b.size(1);
  if (k != k2) {
    throw std::invalid_argument("matmul: inner sizes differ for " + shape_to_string(a.shape()) +
                                (transpose_a ? "^T" : "") + " and " + shape_to_string(b.shape()) +
                                (transpose_b ? "^T" : ""));
  }
  Tensor<T> c = Tensor<T>::empty({m, n});
  gemm<T>(a.data(), a.size(0), a.size(1), transpose_a, b.data(), b.size(0), b.size(1), transpose_b, c.data(), false);
  return record(c, "matmul", {a, b},
                [a, b, transpose_a, transpose_b](const Tensor<T>& g, const std::vector<bool>& needs) {
                  std::vector<Tensor<T>> out(2);
                  if (needs[0])
                    out[0] = transpose_a ? matmul(b, g, transpose_b, true) : matmul(g, b, false, !transpose_b);
                  if (needs[1])
                    out[1] = transpose_b ? matmul(g, a, true, transpose_a) : matmul(a, g, !transpose_a, false);
                  return out;
                });
}

template <typename T>
Tensor<T> linear(const Tensor<T>& x, const Tensor<T>& w, const Tensor<T>& b) {
  Tensor<T> y = matmul(x, w, false, true);
  if (!b.defined()) return y;
  return add(y, reshape(b, {1, b.numel()}));
}

template TensorF matmul(const TensorF&, const TensorF&, bool, bool);
template TensorD matmul(const TensorD&, const TensorD&, bool, bool);
template TensorF linear(const TensorF&, const TensorF&, const TensorF&);
template TensorD linear(const TensorD&, const TensorD&, const TensorD&);

}  // namespace motion
