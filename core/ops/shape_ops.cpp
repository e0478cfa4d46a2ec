#include "core/ops/shape_ops.h"

#include <algorithm>
#include <cstdlib>
#include <numeric>
#include <stdexcept>

#include "core/autograd/node.h"
#include "core/ops/elementwise.h"
#include "core/parallel/thread_pool.h"

namespace motion {
namespace {

int64_t normalize_dim(int64_t dim, int64_t rank, const char* op) {
  const int64_t d = dim < 0 ? dim + rank : dim;
  if (d < 0 || d >= rank) {
    throw std::out_of_range(std::string(op) + ": dimension " + std::to_string(dim) + " out of range for rank " +
                            std::to_string(rank));
  }
  return d;
}

// outer x dim x inner decomposition of a shape around `dim`.
struct Around {
  int64_t outer = 1, size = 1, inner = 1;
};
Around around(const Shape& shape, int64_t dim) {
  Around a;
  for (int64_t i = 0; i < dim; ++i) a.outer *= shape[static_cast<std::size_t>(i)];
  a.size = shape[static_cast<std::size_t>(dim)];
  for (std::size_t i = static_cast<std::size_t>(dim) + 1; i < shape.size(); ++i) a.inner *= shape[i];
  return a;
}

// Index for selecting `picks` along the middle dimension of `a`.
FlatIndex select_index(const Around& a, const std::vector<int64_t>& picks) {
  auto index = std::make_shared<std::vector<int64_t>>();
  index->reserve(static_cast<std::size_t>(a.outer) * picks.size() * static_cast<std::size_t>(a.inner));
  for (int64_t o = 0; o < a.outer; ++o) {
    for (int64_t p : picks) {
      const int64_t base = (o * a.size + p) * a.inner;
      for (int64_t i = 0; i < a.inner; ++i) index->push_back(base + i);
    }
  }
  return index;
}

// Inference transpose of the last two dimensions: one (rows x cols) matrix per leading index.
template <typename T>
Tensor<T> transpose_last_two(const Tensor<T>& x, const Shape& out) {
  const int64_t rows = x.size(x.dim() - 2), cols = x.size(x.dim() - 1);
  const int64_t matrices = rows * cols == 0 ? 0 : x.numel() / (rows * cols);
  Tensor<T> y = Tensor<T>::empty(out);
  const auto transpose_matrices = [&](int64_t begin, int64_t end) {
    for (int64_t m = begin; m < end; ++m) {
      const T* src = x.data() + m * rows * cols;
      T* dst = y.data() + m * rows * cols;
      for (int64_t i = 0; i < rows; ++i)
        for (int64_t j = 0; j < cols; ++j) dst[j * rows + i] = src[i * cols + j];
    }
  };
  parallel_for_elements(matrices, transpose_matrices, rows * cols);
  return y;
}

// y[i] = x[src(i)] for the output in row-major order, src advanced by the
// input's strides permuted into output order (any two dimensions swapped).
template <typename T>
Tensor<T> transpose_strided(const Tensor<T>& x, const Shape& out, const std::vector<int64_t>& in_strides) {
  Tensor<T> y = Tensor<T>::empty(out);
  const T* px = x.data();
  T* py = y.data();
  std::vector<int64_t> counter(out.size(), 0);
  int64_t src = 0;
  const int64_t count = x.numel();
  for (int64_t i = 0; i < count; ++i) {
    py[i] = px[src];
    for (std::size_t d = out.size(); d-- > 0;) {
      src += in_strides[d];
      if (++counter[d] < out[d]) break;
      src -= in_strides[d] * out[d];
      counter[d] = 0;
    }
  }
  return y;
}

}  // namespace

template <typename T>
Tensor<T> gather(const Tensor<T>& x, FlatIndex index, const Shape& shape) {
  if (static_cast<int64_t>(index->size()) != shape_numel(shape)) {
    throw std::invalid_argument("gather: index of " + std::to_string(index->size()) + " entries for shape " +
                                shape_to_string(shape));
  }
  Tensor<T> y = Tensor<T>::empty(shape);
  const T* px = x.data();
  T* py = y.data();
  const int64_t n = x.numel();
  const int64_t* idx = index->data();
  const int64_t count = y.numel();
  for (int64_t i = 0; i < count; ++i) {
    if (idx[i] < 0 || idx[i] >= n) throw std::out_of_range("gather: index out of range");
    py[i] = px[idx[i]];
  }
  const Shape in_shape = x.shape();
  return record(y, "gather", {x}, [index, in_shape](const Tensor<T>& g, const std::vector<bool>&) {
    return std::vector<Tensor<T>>{scatter_add(g, index, in_shape)};
  });
}

template <typename T>
Tensor<T> scatter_add(const Tensor<T>& g, FlatIndex index, const Shape& shape) {
  if (static_cast<int64_t>(index->size()) != g.numel()) {
    throw std::invalid_argument("scatter_add: index of " + std::to_string(index->size()) + " entries for " +
                                std::to_string(g.numel()) + " values");
  }
  Tensor<T> y = Tensor<T>::zeros(shape);
  const T* pg = g.data();
  T* py = y.data();
  const int64_t n = y.numel();
  const int64_t* idx = index->data();
  const int64_t count = g.numel();
  for (int64_t i = 0; i < count; ++i) {
    if (idx[i] < 0 || idx[i] >= n) throw std::out_of_range("scatter_add: index out of range");
    py[idx[i]] += pg[i];
  }
  const Shape g_shape = g.shape();
  return record(y, "scatter_add", {g}, [index, g_shape](const Tensor<T>& gy, const std::vector<bool>&) {
    return std::vector<Tensor<T>>{gather(gy, index, g_shape)};
  });
}

template <typename T>
Tensor<T> reshape(const Tensor<T>& x, Shape shape) {
  int64_t known = 1, infer = -1;
  for (std::size_t i = 0; i < shape.size(); ++i) {
    if (shape[i] == -1) {
      if (infer >= 0) throw std::invalid_argument("reshape: more than one -1 in " + shape_to_string(shape));
      infer = static_cast<int64_t>(i);
    } else {
      known *= shape[i];
    }
  }
  if (infer >= 0) {
    if (known == 0 || x.numel() % known != 0) {
      throw std::invalid_argument("reshape of " + shape_to_string(x.shape()) + " to " + shape_to_string(shape));
    }
    shape[static_cast<std::size_t>(infer)] = x.numel() / known;
  }
  if (shape == x.shape()) return x;
  Tensor<T> y = x.reshape_view(shape);
  const Shape in_shape = x.shape();
  return record(y, "reshape", {x}, [in_shape](const Tensor<T>& g, const std::vector<bool>&) {
    return std::vector<Tensor<T>>{reshape(g, in_shape)};
  });
}

template <typename T>
Tensor<T> transpose(const Tensor<T>& x, int64_t dim0, int64_t dim1) {
  const int64_t rank = x.dim();
  const int64_t d0 = normalize_dim(dim0, rank, "transpose");
  const int64_t d1 = normalize_dim(dim1, rank, "transpose");
  if (d0 == d1) return x;
  const Shape& in = x.shape();
  Shape out = in;
  std::swap(out[static_cast<std::size_t>(d0)], out[static_cast<std::size_t>(d1)]);
  // strides of the input, permuted into output order
  std::vector<int64_t> in_strides(in.size());
  int64_t s = 1;
  for (std::size_t i = in.size(); i-- > 0;) {
    in_strides[i] = s;
    s *= in[i];
  }
  std::swap(in_strides[static_cast<std::size_t>(d0)], in_strides[static_cast<std::size_t>(d1)]);
  Tensor<T> y = d0 + d1 == 2 * rank - 3 && std::abs(d0 - d1) == 1 ? transpose_last_two(x, out)
                                                                  : transpose_strided(x, out, in_strides);
  // The adjoint of a transpose is the same transpose: differentiable again as it is.
  return record(y, "transpose", {x}, [d0, d1](const Tensor<T>& g, const std::vector<bool>&) {
    return std::vector<Tensor<T>>{transpose(g, d0, d1)};
  });
}

template <typename T>
Tensor<T> slice(const Tensor<T>& x, int64_t dim, int64_t start, int64_t length) {
  const int64_t d = normalize_dim(dim, x.dim(), "slice");
  const int64_t size = x.size(d);
  if (start < 0 || length < 0 || start + length > size) {
    throw std::out_of_range("slice [" + std::to_string(start) + ", " + std::to_string(start + length) +
                            ") of a dimension of size " + std::to_string(size));
  }
  std::vector<int64_t> picks(static_cast<std::size_t>(length));
  std::iota(picks.begin(), picks.end(), start);
  return index_select(x, d, picks);
}

template <typename T>
Tensor<T> index_select(const Tensor<T>& x, int64_t dim, const std::vector<int64_t>& indices) {
  const int64_t d = normalize_dim(dim, x.dim(), "index_select");
  for (int64_t i : indices) {
    if (i < 0 || i >= x.size(d)) {
      throw std::out_of_range("index_select: index " + std::to_string(i) + " for a dimension of size " +
                              std::to_string(x.size(d)));
    }
  }
  Shape out = x.shape();
  out[static_cast<std::size_t>(d)] = static_cast<int64_t>(indices.size());
  const Around a = around(x.shape(), d);
  if (!should_record<T>({x})) {  // inference: copy the picked blocks, no index
    Tensor<T> y = Tensor<T>::empty(out);
    T* py = y.data();
    for (int64_t o = 0; o < a.outer; ++o) {
      for (const int64_t pick : indices) py = std::copy_n(x.data() + (o * a.size + pick) * a.inner, a.inner, py);
    }
    return y;
  }
  return gather(x, select_index(a, indices), out);
}

template <typename T>
Tensor<T> concat(const std::vector<Tensor<T>>& parts, int64_t dim) {
  if (parts.empty()) throw std::invalid_argument("concat of no tensors");
  const int64_t d = normalize_dim(dim, parts[0].dim(), "concat");
  Shape out = parts[0].shape();
  int64_t total = 0;
  for (const auto& p : parts) {
    Shape s = p.shape();
    if (s.size() != out.size()) throw std::invalid_argument("concat: tensors of different rank");
    s[static_cast<std::size_t>(d)] = out[static_cast<std::size_t>(d)];
    if (s != out) {
      throw std::invalid_argument("concat: shape " + shape_to_string(p.shape()) + " does not match " +
                                  shape_to_string(parts[0].shape()) + " outside dimension " + std::to_string(d));
    }
    total += p.size(d);
  }
  out[static_cast<std::size_t>(d)] = total;
  const Around whole = around(out, d);
  // Each part is scattered into its place; scatter_add's adjoint (gather) gives the part gradients.
  Tensor<T> y;
  int64_t offset = 0;
  for (const auto& p : parts) {
    std::vector<int64_t> picks(static_cast<std::size_t>(p.size(d)));
    std::iota(picks.begin(), picks.end(), offset);
    offset += p.size(d);
    Tensor<T> placed = scatter_add(p, select_index(whole, picks), out);
    y = y.defined() ? add(y, placed) : placed;
  }
  return y;
}

#define MOTION_INSTANTIATE(T)                                                              \
  template Tensor<T> gather(const Tensor<T>&, FlatIndex, const Shape&);                    \
  template Tensor<T> scatter_add(const Tensor<T>&, FlatIndex, const Shape&);               \
  template Tensor<T> reshape(const Tensor<T>&, Shape);                                     \
  template Tensor<T> transpose(const Tensor<T>&, int64_t, int64_t);                        \
  template Tensor<T> slice(const Tensor<T>&, int64_t, int64_t, int64_t);                   \
  template Tensor<T> index_select(const Tensor<T>&, int64_t, const std::vector<int64_t>&); \
  template Tensor<T> concat(const std::vector<Tensor<T>>&, int64_t);
MOTION_INSTANTIATE(float)
MOTION_INSTANTIATE(double)
#undef MOTION_INSTANTIATE

}  // namespace motion
