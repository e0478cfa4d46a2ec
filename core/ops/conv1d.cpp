#include "core/ops/conv1d.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "core/autograd/node.h"
#include "core/ops/gemm.h"
#include "core/ops/gemm_invariant.h"
#include "core/ops/nearest_steps.h"
#include "core/parallel/run_concurrently.h"
#include "core/parallel/thread_pool.h"

namespace motion {
namespace {

// in_length is the length the kernel runs over: the input's own
// (source_length) times options.upsample.
struct ConvGeometry {
  int64_t batch, in_channels, out_channels, kernel, source_length, in_length, out_length;
  Conv1dOptions options;
  int64_t columns() const { return batch * out_length; }
  int64_t patch() const { return in_channels * kernel; }
};

ConvGeometry geometry(int64_t batch, int64_t in_channels, int64_t out_channels, int64_t kernel, int64_t source_length,
                      const Conv1dOptions& options) {
  if (options.stride < 1 || options.dilation < 1 || options.padding < 0 || options.upsample < 1) {
    throw std::invalid_argument("conv1d: stride, dilation and upsample must be >= 1 and padding >= 0");
  }
  const int64_t in_length = source_length * options.upsample;
  ConvGeometry g{batch, in_channels, out_channels, kernel, source_length, in_length, 0, options};
  g.out_length = conv1d_output_length(source_length, kernel, options);
  if (g.out_length < 1) {
    throw std::invalid_argument("conv1d: input length " + std::to_string(in_length) + " too short for kernel " +
                                std::to_string(kernel) + " with this padding and dilation");
  }
  return g;
}

// The output positions t in [first, last) whose input index t*stride + offset
// lies inside [0, length).
struct ValidSpan {
  int64_t first, last;
};
ValidSpan valid_span(int64_t offset, int64_t stride, int64_t length, int64_t out_length) {
  // smallest t with t*stride + offset >= 0, and one past the largest with t*stride + offset < length
  const int64_t first = offset >= 0 ? 0 : (-offset + stride - 1) / stride;
  const int64_t last = length - offset <= 0 ? 0 : (length - offset - 1) / stride + 1;
  return {std::min(first, out_length), std::clamp(last, std::min(first, out_length), out_length)};
}

// cols[(c*K + k), b*T_out + t] = x[b, c, t*s + k*d - p]: each patch row's valid span per sample,
// for any output length and stride.
template <typename T>
void im2col_any_length(const T* source, const ConvGeometry& g, T* cols) {
  Tensor<T> upsampled;
  const T* x = kernel_input(source, g, upsampled);
  const int64_t ncols = g.columns(), stride = g.options.stride;
  // A thread wake-up costs a few microseconds: give each chunk >= ~16k copies.
  const int64_t min_rows = std::max<int64_t>(1, 16384 / std::max<int64_t>(1, ncols));
  parallel_for(g.patch(), min_rows, [&](int64_t begin, int64_t end) {
    for (int64_t row = begin; row < end; ++row) {
      const int64_t c = row / g.kernel, k = row % g.kernel;
      const int64_t offset = k * g.options.dilation - g.options.padding;
      const ValidSpan span = valid_span(offset, stride, g.in_length, g.out_length);
      T* out = cols + row * ncols;
      for (int64_t b = 0; b < g.batch; ++b, out += g.out_length) {
        const T* src = x + (b * g.in_channels + c) * g.in_length;
        for (int64_t t = 0; t < span.first; ++t) out[t] = T(0);  // loops, not memset calls: 0-2 values
        // Constant strides for the networks' convolutions: loops the compiler vectorises (spans are 4-32 long,
        // too short for a memcpy call to pay).
        if (stride == 1) {
          for (int64_t t = span.first; t < span.last; ++t) out[t] = src[t + offset];
        } else if (stride == 2) {
          for (int64_t t = span.first; t < span.last; ++t) out[t] = src[2 * t + offset];
        } else {
          for (int64_t t = span.first; t < span.last; ++t) out[t] = src[t * stride + offset];
        }
        for (int64_t t = span.last; t < g.out_length; ++t) out[t] = T(0);
      }
    }
  });
}

// x, each value repeated `upsample` times along time, with `padding` zeros on
// each side of every (b, c) row: (B*C) x (L + 2p) for the upsampled length L,
// in a tensor buffer (the buffer cache's, not malloc's, once warm). Every
// index t*s + k*d - p of a patch lies in [-p, L + p), so every copy of
// im2col_fixed_length reads inside it.
template <typename T>
Tensor<T> zero_padded_rows(const T* x, const ConvGeometry& g) {
  const int64_t p = g.options.padding, padded_length = g.in_length + 2 * p, factor = g.options.upsample;
  Tensor<T> padded = Tensor<T>::empty({g.batch * g.in_channels, padded_length});
  const auto pad_rows = [&](int64_t begin, int64_t end) {
    for (int64_t row = begin; row < end; ++row) {
      T* out = padded.data() + row * padded_length;
      std::fill_n(out, p, T(0));
      repeat_steps_into(x + row * g.source_length, g.source_length, factor, out + p);
      std::fill_n(out + p + g.in_length, p, T(0));
    }
  };
  parallel_for_elements(g.batch * g.in_channels, pad_rows, padded_length);
  return padded;
}

// x as the kernel reads it: itself, or (upsample > 1) its upsampled copy in `keep`.
template <typename T>
const T* kernel_input(const T* x, const ConvGeometry& g, Tensor<T>& keep) {
  const int64_t factor = g.options.upsample;
  if (factor == 1) return x;
  keep = Tensor<T>::empty({g.batch * g.in_channels, g.in_length});
  repeat_steps_into(x, g.batch * g.in_channels * g.source_length, factor, keep.data());
  return keep.data();
}

// im2col for an output length and stride known at compile time, from the
// zero-padded rows: no spans to work out, and copies of 4-32 values that
// the compiler unrolls and vectorises (the per-sample spans made the
// general loop an eighth of a critic step at batch 64, one thread).
template <typename T, int64_t OutLength, int64_t Stride>
void im2col_fixed_length(const T* x, const ConvGeometry& g, T* cols) {
  const Tensor<T> padded = zero_padded_rows(x, g);
  const int64_t padded_length = g.in_length + 2 * g.options.padding, ncols = g.columns();
  const int64_t sample_stride = g.in_channels * padded_length;
  const int64_t min_rows = std::max<int64_t>(1, 16384 / std::max<int64_t>(1, ncols));
  parallel_for(g.patch(), min_rows, [&](int64_t begin, int64_t end) {
    for (int64_t row = begin; row < end; ++row) {
      const int64_t c = row / g.kernel, k = row % g.kernel;
      const T* src = padded.data() + c * padded_length + k * g.options.dilation;
      T* out = cols + row * ncols;
      for (int64_t b = 0; b < g.batch; ++b, out += OutLength, src += sample_stride) {
        for (int64_t t = 0; t < OutLength; ++t) out[t] = src[t * Stride];
      }
    }
  });
}

// Calls f(length, stride), both std::integral_constant, for the networks'
// convolutions (output lengths 4, 8, 16 and 32 at strides 1 and 2); false
// for any other geometry.
template <typename F>
bool with_fixed_length(const ConvGeometry& g, F&& f) {
  const int64_t stride = g.options.stride;
  if (stride != 1 && stride != 2) return false;
  const auto at = [&](auto length) {
    if (stride == 1) {
      f(length, std::integral_constant<int64_t, 1>{});
    } else {
      f(length, std::integral_constant<int64_t, 2>{});
    }
    return true;
  };
  switch (g.out_length) {
    case 4:
      return at(std::integral_constant<int64_t, 4>{});
    case 8:
      return at(std::integral_constant<int64_t, 8>{});
    case 16:
      return at(std::integral_constant<int64_t, 16>{});
    case 32:
      return at(std::integral_constant<int64_t, 32>{});
    default:
      return false;
  }
}

// The networks' convolutions take a fixed-length copy; any other geometry
// the general one. Both write the same values.
template <typename T>
void im2col(const T* x, const ConvGeometry& g, T* cols) {
  const bool fixed = with_fixed_length(g, [&](auto length, auto stride) {
    im2col_fixed_length<T, decltype(length)::value, decltype(stride)::value>(x, g, cols);
  });
  if (!fixed) im2col_any_length(x, g, cols);
}

// The transpose of im2col, one contiguous patch per output position:
// rows[b*T_out + t, (c*K + k)] = x[b, c, t*s + k*d - p]  (for gemm_nt_narrow).
template <typename T>
void im2row(const T* source, const ConvGeometry& g, T* rows) {
  Tensor<T> upsampled;
  const T* x = kernel_input(source, g, upsampled);
  const int64_t patch = g.patch(), kernel = g.kernel, dilation = g.options.dilation;
  for (int64_t b = 0; b < g.batch; ++b) {
    for (int64_t t = 0; t < g.out_length; ++t) {
      T* out = rows + (b * g.out_length + t) * patch;
      const int64_t first = t * g.options.stride - g.options.padding;  // input index of k = 0
      const bool inside = first >= 0 && first + (kernel - 1) * dilation < g.in_length;
      const T* src = x + b * g.in_channels * g.in_length + first;
      for (int64_t c = 0; c < g.in_channels; ++c, src += g.in_length, out += kernel) {
        if (inside) {  // most positions: no bounds to check
          for (int64_t k = 0; k < kernel; ++k) out[k] = src[k * dilation];
        } else {
          for (int64_t k = 0; k < kernel; ++k) {
            const int64_t i = first + k * dilation;
            out[k] = (i >= 0 && i < g.in_length) ? src[k * dilation] : T(0);
          }
        }
      }
    }
  }
}

// im2row for a kernel width known at compile time and dilation 1, from the
// zero-padded rows: copies of Kernel values with no bounds to check.
template <typename T, int64_t Kernel>
void im2row_fixed_kernel(const T* x, const ConvGeometry& g, T* rows) {
  const Tensor<T> padded = zero_padded_rows(x, g);
  const int64_t padded_length = g.in_length + 2 * g.options.padding, patch = g.patch(), stride = g.options.stride;
  const int64_t min_samples = std::max<int64_t>(1, 16384 / std::max<int64_t>(1, g.out_length * patch));
  parallel_for(g.batch, min_samples, [&](int64_t begin, int64_t end) {
    for (int64_t b = begin; b < end; ++b) {
      for (int64_t t = 0; t < g.out_length; ++t) {
        T* out = rows + (b * g.out_length + t) * patch;
        const T* src = padded.data() + b * g.in_channels * padded_length + t * stride;
        for (int64_t c = 0; c < g.in_channels; ++c, src += padded_length, out += Kernel) {
          for (int64_t k = 0; k < Kernel; ++k) out[k] = src[k];
        }
      }
    }
  });
}

// The networks' kernel widths (3 and 5, dilation 1) take a fixed-width copy; both write the same values.
template <typename T>
void im2row_any(const T* x, const ConvGeometry& g, T* rows) {
  if (g.options.dilation == 1 && g.kernel == 5) return im2row_fixed_kernel<T, 5>(x, g, rows);
  if (g.options.dilation == 1 && g.kernel == 3) return im2row_fixed_kernel<T, 3>(x, g, rows);
  im2row(x, g, rows);
}

// Up to this many output columns (batch x output length), with patches of at
// least kNarrowConvPatch values, an AVX-512 build's forward pass uses im2row +
// gemm_nt_narrow instead of im2col + gemm (measured: the generator's three
// convolutions at batch 1; the classifier's short patches stay faster with gemm).
// Without AVX-512 the kernel's 4 x 8 blocks of 16 lanes do not fit in the 16
// vector registers: on the AVX2 machine it took 1.2-2.3 x the time of gemm()
// for those three products (docs/benchmarks.md), so gemm serves them.
constexpr int64_t kNarrowConvColumns = 32;
constexpr int64_t kNarrowConvPatch = 256;
#ifdef __AVX512F__
constexpr bool kNarrowKernelPays = true;
#else
constexpr bool kNarrowKernelPays = false;
#endif

// gx[b, c, t*s + k*d - p] += cols[(c*K + k), b*T_out + t]; channels split over threads.
template <typename T>
void col2im_any_length(const T* cols, const ConvGeometry& g, T* gx) {
  const int64_t factor = g.options.upsample;
  Tensor<T> upsampled;
  if (factor > 1) upsampled = Tensor<T>::empty({g.batch * g.in_channels, g.in_length});
  T* x = factor > 1 ? upsampled.data() : gx;
  const int64_t ncols = g.columns(), stride = g.options.stride;
  const int64_t min_channels = std::max<int64_t>(1, 16384 / std::max<int64_t>(1, g.kernel * ncols));
  std::vector<ValidSpan> spans;  // per kernel tap
  for (int64_t k = 0; k < g.kernel; ++k) {
    spans.push_back(valid_span(k * g.options.dilation - g.options.padding, stride, g.in_length, g.out_length));
  }
  parallel_for(g.in_channels, min_channels, [&](int64_t begin, int64_t end) {
    for (int64_t c = begin; c < end; ++c) {
      for (int64_t b = 0; b < g.batch; ++b) {
        T* dst = x + (b * g.in_channels + c) * g.in_length;
        for (int64_t i = 0; i < g.in_length; ++i) dst[i] = T(0);
        for (int64_t k = 0; k < g.kernel; ++k) {
          const int64_t offset = k * g.options.dilation - g.options.padding;
          const ValidSpan span = spans[static_cast<std::size_t>(k)];
          const T* src = cols + (c * g.kernel + k) * ncols + b * g.out_length;
          for (int64_t t = span.first; t < span.last; ++t) dst[t * stride + offset] += src[t];
        }
      }
    }
  });
  if (factor > 1) sum_steps_into(x, g.batch * g.in_channels * g.source_length, factor, gx);
}

// col2im for an output length and stride known at compile time: each (b, c)
// row summed in a zero-padded row (every t*s + k*d lies in [0, L + 2p)), the
// taps in the same order as the general loop, then its inside copied out
// (or folded onto x's own length when upsampled).
template <typename T, int64_t OutLength, int64_t Stride>
void col2im_fixed_length(const T* cols, const ConvGeometry& g, T* x) {
  const int64_t ncols = g.columns(), p = g.options.padding, dilation = g.options.dilation;
  const int64_t padded_length = g.in_length + 2 * p;
  const int64_t min_channels = std::max<int64_t>(1, 16384 / std::max<int64_t>(1, g.kernel * ncols));
  parallel_for(g.in_channels, min_channels, [&](int64_t begin, int64_t end) {
    std::vector<T> row(static_cast<std::size_t>(padded_length));
    for (int64_t c = begin; c < end; ++c) {
      for (int64_t b = 0; b < g.batch; ++b) {
        std::fill(row.begin(), row.end(), T(0));
        for (int64_t k = 0; k < g.kernel; ++k) {
          const T* src = cols + (c * g.kernel + k) * ncols + b * OutLength;
          T* acc = row.data() + k * dilation;
          for (int64_t t = 0; t < OutLength; ++t) acc[t * Stride] += src[t];
        }
        // the inside of the row, folded onto x's own length when upsampled
        sum_steps_into(row.data() + p, g.source_length, g.options.upsample,
                       x + (b * g.in_channels + c) * g.source_length);
      }
    }
  });
}

// The networks' convolutions take a fixed-length sum (as im2col); both write the same values.
template <typename T>
void col2im(const T* cols, const ConvGeometry& g, T* x) {
  const bool fixed = with_fixed_length(g, [&](auto length, auto stride) {
    col2im_fixed_length<T, decltype(length)::value, decltype(stride)::value>(cols, g, x);
  });
  if (!fixed) col2im_any_length(cols, g, x);
}

// (B, C, T) <-> (C, B*T)
template <typename T>
void batch_major_to_channel_major(const T* src, int64_t batch, int64_t channels, int64_t length, T* dst) {
  parallel_for_elements(
      batch,
      [&](int64_t begin, int64_t end) {
        for (int64_t b = begin; b < end; ++b)
          for (int64_t c = 0; c < channels; ++c)
            std::copy_n(src + (b * channels + c) * length, length, dst + c * batch * length + b * length);
      },
      channels * length);
}
template <typename T>
void channel_major_to_batch_major(const T* src, int64_t batch, int64_t channels, int64_t length, T* dst) {
  parallel_for_elements(
      batch,
      [&](int64_t begin, int64_t end) {
        for (int64_t b = begin; b < end; ++b)
          for (int64_t c = 0; c < channels; ++c)
            std::copy_n(src + c * batch * length + b * length, length, dst + (b * channels + c) * length);
      },
      channels * length);
}

// gx[b, c, i] = the sum over f < upsample of src[c, b*L + i*upsample + f]:
// a channel-major gradient of the (upsampled) input, as x's batch-major one.
template <typename T>
void fold_to_batch_major(const T* src, const ConvGeometry& g, T* gx) {
  const int64_t length = g.in_length, factor = g.options.upsample;
  parallel_for_elements(
      g.batch,
      [&](int64_t begin, int64_t end) {
        for (int64_t b = begin; b < end; ++b)
          for (int64_t c = 0; c < g.in_channels; ++c) {
            sum_steps_into(src + c * g.batch * length + b * length, g.source_length, factor,
                           gx + (b * g.in_channels + c) * g.source_length);
          }
      },
      g.in_channels * length);
}

// The input gradient of a stride-1 convolution with no more output than
// input channels, as a direct convolution of grad_y: its weights flipped
// along k with the channels swapped, padding d(K-1) - p. One im2col of grad_y
// (C_out K rows instead of the C_in K that col2im would sum). False when the
// geometry does not allow it.
template <typename T>
bool stride_one_input_gradient(const Tensor<T>& grad_y, const Tensor<T>& w, const ConvGeometry& g, T* gx) {
  const int64_t reach = g.options.dilation * (g.kernel - 1);
  if (g.options.stride != 1 || g.options.padding > reach || g.out_channels > g.in_channels) return false;
  const Conv1dOptions flipped{1, reach - g.options.padding, g.options.dilation, 1};
  const ConvGeometry t = geometry(g.batch, g.out_channels, g.in_channels, g.kernel, g.out_length, flipped);
  Tensor<T> cols = Tensor<T>::empty({t.patch(), t.columns()});
  im2col(grad_y.data(), t, cols.data());
  Tensor<T> wt = Tensor<T>::empty({g.in_channels, t.patch()});
  const T* pw = w.data();
  T* pt = wt.data();
  const auto flip_rows = [&](int64_t begin, int64_t end) {
    for (int64_t c = begin; c < end; ++c)
      for (int64_t o = 0; o < g.out_channels; ++o)
        for (int64_t k = 0; k < g.kernel; ++k)
          pt[c * t.patch() + o * g.kernel + k] = pw[(o * g.in_channels + c) * g.kernel + g.kernel - 1 - k];
  };
  parallel_for_elements(g.in_channels, flip_rows, t.patch());
  Tensor<T> gx2 = Tensor<T>::empty({g.in_channels, t.columns()});
  gemm<T>(wt.data(), g.in_channels, t.patch(), false, cols.data(), t.patch(), t.columns(), false, gx2.data(), false);
  fold_to_batch_major(gx2.data(), g, gx);
  return true;
}

void check_rank3(const Shape& s, const char* what, const char* op) {
  if (s.size() != 3) {
    throw std::invalid_argument(std::string(op) + ": " + what + " must be 3-D, got " + shape_to_string(s));
  }
}

// A node's two gradients (input and weight: independent products of the
// same size), each as its own task (run_concurrently) when both are wanted.
template <typename T, typename First, typename Second>
std::vector<Tensor<T>> gradients(const std::vector<bool>& needs, First first, Second second) {
  std::vector<Tensor<T>> out(2);
  if (needs[0] && needs[1]) {
    run_concurrently({[&] { out[0] = first(); }, [&] { out[1] = second(); }});
    return out;
  }
  if (needs[0]) out[0] = first();
  if (needs[1]) out[1] = second();
  return out;
}

}  // namespace

int64_t conv1d_output_length(int64_t input_length, int64_t kernel, const Conv1dOptions& o) {
  input_length *= o.upsample;
  // Integer division truncates towards zero, so a kernel span longer than the padded input must be caught first.
  const int64_t last_start = input_length + 2 * o.padding - o.dilation * (kernel - 1) - 1;
  if (last_start < 0) return 0;
  return last_start / o.stride + 1;
}

template <typename T>
Tensor<T> conv1d(const Tensor<T>& x, const Tensor<T>& w, const Conv1dOptions& options) {
  check_rank3(x.shape(), "input", "conv1d");
  check_rank3(w.shape(), "weight", "conv1d");
  if (x.size(1) != w.size(1)) {
    throw std::invalid_argument("conv1d: input has " + std::to_string(x.size(1)) + " channels, weight expects " +
                                std::to_string(w.size(1)));
  }
  const ConvGeometry g = geometry(x.size(0), x.size(1), w.size(0), w.size(2), x.size(2), options);
  Tensor<T> y2 = Tensor<T>::empty({g.out_channels, g.columns()});
  if (kNarrowKernelPays && !uses_batch_invariant_gemm<T>() && g.columns() <= kNarrowConvColumns &&
      g.patch() >= kNarrowConvPatch) {
    Tensor<T> rows = Tensor<T>::empty({g.columns(), g.patch()});
    im2row(x.data(), g, rows.data());
    gemm_nt_narrow<T>(w.data(), g.out_channels, g.patch(), rows.data(), g.columns(), y2.data());
  } else {
    Tensor<T> cols = Tensor<T>::empty({g.patch(), g.columns()});
    im2col(x.data(), g, cols.data());
    gemm<T>(w.data(), g.out_channels, g.patch(), false, cols.data(), g.patch(), g.columns(), false, y2.data(), false);
  }
  Tensor<T> y = Tensor<T>::empty({g.batch, g.out_channels, g.out_length});
  channel_major_to_batch_major(y2.data(), g.batch, g.out_channels, g.out_length, y.data());
  const int64_t in_length = g.source_length, kernel = g.kernel;
  return record(y, "conv1d", {x, w},
                [x, w, in_length, kernel, options](const Tensor<T>& gy, const std::vector<bool>& needs) {
                  return gradients<T>(
                      needs, [&] { return conv1d_backward_input(gy, w, in_length, options); },
                      [&] { return conv1d_backward_weight(x, gy, kernel, options); });
                });
}

template <typename T>
Tensor<T> conv1d_backward_input(const Tensor<T>& grad_y, const Tensor<T>& w, int64_t input_length,
                                const Conv1dOptions& options) {
  check_rank3(grad_y.shape(), "grad_y", "conv1d_backward_input");
  check_rank3(w.shape(), "weight", "conv1d_backward_input");
  const ConvGeometry g = geometry(grad_y.size(0), w.size(1), w.size(0), w.size(2), input_length, options);
  if (grad_y.size(1) != g.out_channels || grad_y.size(2) != g.out_length) {
    throw std::invalid_argument("conv1d_backward_input: grad_y of shape " + shape_to_string(grad_y.shape()) +
                                " does not match the weight and input length");
  }
  Tensor<T> gx = Tensor<T>::empty({g.batch, g.in_channels, g.source_length});
  if (!stride_one_input_gradient(grad_y, w, g, gx.data())) {
    Tensor<T> g2 = Tensor<T>::empty({g.out_channels, g.columns()});
    batch_major_to_channel_major(grad_y.data(), g.batch, g.out_channels, g.out_length, g2.data());
    Tensor<T> cols = Tensor<T>::empty({g.patch(), g.columns()});
    gemm<T>(w.data(), g.out_channels, g.patch(), true, g2.data(), g.out_channels, g.columns(), false, cols.data(),
            false);
    col2im(cols.data(), g, gx.data());
  }
  const int64_t kernel = g.kernel;
  return record(gx, "conv1d_backward_input", {grad_y, w},
                [grad_y, w, kernel, options](const Tensor<T>& G, const std::vector<bool>& needs) {
                  return gradients<T>(
                      needs, [&] { return conv1d(G, w, options); },
                      [&] { return conv1d_backward_weight(G, grad_y, kernel, options); });
                });
}

template <typename T>
Tensor<T> conv1d_backward_weight(const Tensor<T>& x, const Tensor<T>& grad_y, int64_t kernel,
                                 const Conv1dOptions& options) {
  check_rank3(x.shape(), "input", "conv1d_backward_weight");
  check_rank3(grad_y.shape(), "grad_y", "conv1d_backward_weight");
  const ConvGeometry g = geometry(x.size(0), x.size(1), grad_y.size(1), kernel, x.size(2), options);
  if (grad_y.size(0) != g.batch || grad_y.size(2) != g.out_length) {
    throw std::invalid_argument("conv1d_backward_weight: grad_y of shape " + shape_to_string(grad_y.shape()) +
                                " does not match the input " + shape_to_string(x.shape()));
  }
  Tensor<T> g2 = Tensor<T>::empty({g.out_channels, g.columns()});
  batch_major_to_channel_major(grad_y.data(), g.batch, g.out_channels, g.out_length, g2.data());
  Tensor<T> gw = Tensor<T>::empty({g.out_channels, g.in_channels, g.kernel});
  if (uses_batch_invariant_gemm<T>()) {
    // Patches as rows: both operands row-major, which its kernel reads where they lie.
    Tensor<T> rows = Tensor<T>::empty({g.columns(), g.patch()});
    im2row_any(x.data(), g, rows.data());
    gemm<T>(g2.data(), g.out_channels, g.columns(), false, rows.data(), g.columns(), g.patch(), false, gw.data(),
            false);
  } else {
    Tensor<T> cols = Tensor<T>::empty({g.patch(), g.columns()});
    im2col(x.data(), g, cols.data());
    gemm<T>(g2.data(), g.out_channels, g.columns(), false, cols.data(), g.patch(), g.columns(), true, gw.data(), false);
  }
  const int64_t in_length = g.source_length;
  return record(gw, "conv1d_backward_weight", {x, grad_y},
                [x, grad_y, in_length, options](const Tensor<T>& G, const std::vector<bool>& needs) {
                  return gradients<T>(
                      needs, [&] { return conv1d_backward_input(grad_y, G, in_length, options); },
                      [&] { return conv1d(x, G, options); });
                });
}

template TensorF conv1d(const TensorF&, const TensorF&, const Conv1dOptions&);
template TensorD conv1d(const TensorD&, const TensorD&, const Conv1dOptions&);
template TensorF conv1d_backward_input(const TensorF&, const TensorF&, int64_t, const Conv1dOptions&);
template TensorD conv1d_backward_input(const TensorD&, const TensorD&, int64_t, const Conv1dOptions&);
template TensorF conv1d_backward_weight(const TensorF&, const TensorF&, int64_t, const Conv1dOptions&);
template TensorD conv1d_backward_weight(const TensorD&, const TensorD&, int64_t, const Conv1dOptions&);

}  // namespace motion
