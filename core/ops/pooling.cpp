#include "core/ops/pooling.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/autograd/node.h"
#include "core/ops/nearest_steps.h"
#include "core/ops/shape_ops.h"

namespace motion {

template <typename T>
Tensor<T> max_pool1d(const Tensor<T>& x, int64_t kernel, int64_t stride) {
  if (x.dim() != 3) throw std::invalid_argument("max_pool1d needs (B, C, T), got " + shape_to_string(x.shape()));
  if (kernel < 1 || stride < 1) throw std::invalid_argument("max_pool1d: kernel and stride must be >= 1");
  const int64_t rows = x.size(0) * x.size(1), length = x.size(2);
  if (length < kernel) {
    throw std::invalid_argument("max_pool1d: length " + std::to_string(length) + " shorter than kernel " +
                                std::to_string(kernel));
  }
  const int64_t out_length = (length - kernel) / stride + 1;
  const T* px = x.data();
  if (!should_record<T>({x})) {  // inference: no index for a backward pass
    Tensor<T> y = Tensor<T>::empty({x.size(0), x.size(1), out_length});
    T* py = y.data();
    // Window element by element across the row (the same comparisons, in the same order, per output; the
    // inner loops vectorise).
    for (int64_t r = 0; r < rows; ++r) {
      const T* row = px + r * length;
      T* best = py + r * out_length;
      for (int64_t t = 0; t < out_length; ++t) best[t] = row[t * stride];
      for (int64_t i = 1; i < kernel; ++i) {
        for (int64_t t = 0; t < out_length; ++t) {
          const T v = row[t * stride + i];
          best[t] = (v > best[t] || std::isnan(v)) ? v : best[t];
        }
      }
    }
    return y;
  }
  auto index = std::make_shared<std::vector<int64_t>>(static_cast<std::size_t>(rows * out_length));
  for (int64_t r = 0; r < rows; ++r) {
    for (int64_t t = 0; t < out_length; ++t) {
      const int64_t start = r * length + t * stride;
      int64_t best = start;
      for (int64_t i = start + 1; i < start + kernel; ++i) {
        if (px[i] > px[best] || std::isnan(px[i])) best = i;
      }
      (*index)[static_cast<std::size_t>(r * out_length + t)] = best;
    }
  }
  return gather(x, index, {x.size(0), x.size(1), out_length});
}

namespace {

// y[b, c, t] = x[b, c, t / factor]: values only.
template <typename T>
Tensor<T> repeat_steps(const Tensor<T>& x, int64_t factor) {
  Tensor<T> y = Tensor<T>::empty({x.size(0), x.size(1), x.size(2) * factor});
  repeat_steps_into(x.data(), x.numel(), factor, y.data());
  return y;
}

// The adjoint of upsample_nearest1d: y[b, c, t] = sum over f < factor of g[b, c, t * factor + f].
template <typename T>
Tensor<T> sum_steps(const Tensor<T>& g, int64_t factor) {
  Tensor<T> y = Tensor<T>::empty({g.size(0), g.size(1), g.size(2) / factor});
  sum_steps_into(g.data(), y.numel(), factor, y.data());
  return record(y, "upsample_nearest1d_backward", {g}, [factor](const Tensor<T>& gy, const std::vector<bool>&) {
    return std::vector<Tensor<T>>{upsample_nearest1d(gy, factor)};
  });
}

}  // namespace

template <typename T>
Tensor<T> upsample_nearest1d(const Tensor<T>& x, int64_t factor) {
  if (x.dim() != 3) {
    throw std::invalid_argument("upsample_nearest1d needs (B, C, T), got " + shape_to_string(x.shape()));
  }
  if (factor < 1) throw std::invalid_argument("upsample_nearest1d: factor must be >= 1");
  return record(
      repeat_steps(x, factor), "upsample_nearest1d", {x},
      [factor](const Tensor<T>& g, const std::vector<bool>&) { return std::vector<Tensor<T>>{sum_steps(g, factor)}; });
}

template TensorF max_pool1d(const TensorF&, int64_t, int64_t);
template TensorD max_pool1d(const TensorD&, int64_t, int64_t);
template TensorF upsample_nearest1d(const TensorF&, int64_t);
template TensorD upsample_nearest1d(const TensorD&, int64_t);

}  // namespace motion
