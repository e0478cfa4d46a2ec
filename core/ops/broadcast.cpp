#include "core/ops/broadcast.h"

#include <stdexcept>

#include "core/autograd/node.h"
#include "core/ops/broadcast_index.h"
#include "core/parallel/thread_pool.h"

namespace motion {

Shape broadcast_shapes(const Shape& a, const Shape& b) {
  const std::size_t rank = std::max(a.size(), b.size());
  Shape out(rank);
  for (std::size_t i = 0; i < rank; ++i) {
    const int64_t da = i < rank - a.size() ? 1 : a[i - (rank - a.size())];
    const int64_t db = i < rank - b.size() ? 1 : b[i - (rank - b.size())];
    if (da != db && da != 1 && db != 1) {
      throw std::invalid_argument("shapes " + shape_to_string(a) + " and " + shape_to_string(b) + " do not broadcast");
    }
    out[i] = da == 1 ? db : da;
  }
  return out;
}

template <typename T>
Tensor<T> broadcast_to(const Tensor<T>& x, const Shape& shape) {
  if (x.shape() == shape) return x;
  if (broadcast_shapes(x.shape(), shape) != shape) {
    throw std::invalid_argument("cannot broadcast " + shape_to_string(x.shape()) + " to " + shape_to_string(shape));
  }
  Tensor<T> y = Tensor<T>::empty(shape);
  const T* src = x.data();
  T* dst = y.data();
  for_each_broadcast(shape, x.shape(), [&](int64_t out_index, int64_t in_index) { dst[out_index] = src[in_index]; });
  const Shape in_shape = x.shape();
  return record(y, "broadcast_to", {x}, [in_shape](const Tensor<T>& g, const std::vector<bool>&) {
    return std::vector<Tensor<T>>{sum_to_shape(g, in_shape)};
  });
}

template <typename T>
Tensor<T> sum_to_shape(const Tensor<T>& x, const Shape& shape) {
  if (x.shape() == shape) return x;
  if (broadcast_shapes(x.shape(), shape) != x.shape()) {
    throw std::invalid_argument("cannot sum " + shape_to_string(x.shape()) + " to " + shape_to_string(shape));
  }
  Tensor<T> y = Tensor<T>::zeros(shape);
  const T* src = x.data();
  T* dst = y.data();
  if (is_channel_vector(x.shape(), shape)) {
    // A bias's gradient: each channel's sum in the order of the general loop
    // (samples, then steps), in a register, the channels split over the threads.
    const int64_t batch = x.size(0), channels = x.size(1), length = x.size(2);
    parallel_for_elements(
        channels,
        [src, dst, batch, channels, length](int64_t begin, int64_t end) {
          for (int64_t c = begin; c < end; ++c) {
            T sum = T(0);
            for (int64_t b = 0; b < batch; ++b) {
              const T* row = src + (b * channels + c) * length;
              for (int64_t t = 0; t < length; ++t) sum += row[t];
            }
            dst[c] = sum;
          }
        },
        batch * length);
  } else {
    for_each_broadcast(x.shape(), shape, [&](int64_t in_index, int64_t out_index) { dst[out_index] += src[in_index]; });
  }
  const Shape in_shape = x.shape();
  return record(y, "sum_to_shape", {x}, [in_shape](const Tensor<T>& g, const std::vector<bool>&) {
    return std::vector<Tensor<T>>{broadcast_to(g, in_shape)};
  });
}

template TensorF broadcast_to(const TensorF&, const Shape&);
template TensorD broadcast_to(const TensorD&, const Shape&);
template TensorF sum_to_shape(const TensorF&, const Shape&);
template TensorD sum_to_shape(const TensorD&, const Shape&);

}  // namespace motion
