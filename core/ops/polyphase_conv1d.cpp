#include "core/ops/polyphase_conv1d.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/autograd/node.h"
#include "core/ops/conv1d.h"
#include "core/ops/shape_ops.h"
#include "core/parallel/thread_pool.h"

namespace motion {
namespace {

// floor(a / 2) for any sign of a.
constexpr int64_t floor_half(int64_t a) { return a >= 0 ? a / 2 : -((-a + 1) / 2); }

// The phase kernels' taps: input steps floor(-p / 2) ... floor((K - p) / 2).
struct PhaseTaps {
  int64_t first, count;
};
constexpr PhaseTaps phase_taps(int64_t kernel, int64_t padding) {
  const int64_t first = floor_half(-padding);
  return {first, floor_half(kernel - padding) - first + 1};
}

// tap[r * K + k]: the tap of phase r that tap k of the direct kernel falls on.
std::vector<int64_t> tap_table(int64_t kernel, int64_t padding, const PhaseTaps& taps) {
  std::vector<int64_t> tap(static_cast<std::size_t>(2 * kernel));
  for (int64_t r = 0; r < 2; ++r) {
    for (int64_t k = 0; k < kernel; ++k)
      tap[static_cast<std::size_t>(r * kernel + k)] = floor_half(r + k - padding) - taps.first;
  }
  return tap;
}

// Rows [begin, end) of the weights' transform (polyphase_weights) for a
// kernel width K and padding P known at compile time, so that each row's
// phase taps are summed in registers: the same sums, in the same order, as
// the general loop.
template <typename T, int64_t K, int64_t P>
void phase_rows_fixed(const T* src, T* dst, int64_t begin, int64_t end, int64_t phase_stride) {
  constexpr PhaseTaps taps = phase_taps(K, P);
  for (int64_t row = begin; row < end; ++row) {
    const T* from = src + row * K;
    for (int64_t r = 0; r < 2; ++r) {
      T sum[taps.count] = {};
      for (int64_t k = 0; k < K; ++k) sum[floor_half(r + k - P) - taps.first] += from[k];
      T* to = dst + r * phase_stride + row * taps.count;
      for (int64_t j = 0; j < taps.count; ++j) to[j] = sum[j];
    }
  }
}

// The same rows of the adjoint (polyphase_weights_adjoint), K and P fixed.
template <typename T, int64_t K, int64_t P>
void adjoint_rows_fixed(const T* src, T* dst, int64_t begin, int64_t end, int64_t phase_stride) {
  constexpr PhaseTaps taps = phase_taps(K, P);
  for (int64_t row = begin; row < end; ++row) {
    const T* even = src + row * taps.count;
    const T* odd = even + phase_stride;
    T* to = dst + row * K;
    for (int64_t k = 0; k < K; ++k)
      to[k] = even[floor_half(k - P) - taps.first] + odd[floor_half(1 + k - P) - taps.first];
  }
}

// The generator's geometry (kernel 5, padding 2) has the fixed loops.
constexpr bool has_fixed_rows(int64_t kernel, int64_t padding) { return kernel == 5 && padding == 2; }

template <typename T>
void check_weights(const Tensor<T>& w, const char* op) {
  if (w.dim() != 3) throw std::invalid_argument(std::string(op) + ": weights must be 3-D");
}

}  // namespace

bool polyphase_fits(int64_t kernel, int64_t padding, int64_t source_length) {
  if (kernel < 1 || padding < 0 || source_length < 1) return false;
  const int64_t direct = 2 * source_length + 2 * padding - kernel + 1;
  const PhaseTaps taps = phase_taps(kernel, padding);
  const int64_t one = source_length - 2 * taps.first - taps.count + 1;
  return direct >= 2 && direct % 2 == 0 && one == direct / 2;
}

template <typename T>
Tensor<T> polyphase_weights(const Tensor<T>& w, int64_t padding) {
  check_weights(w, "polyphase_weights");
  if (padding < 0) throw std::invalid_argument("polyphase_weights: padding must be >= 0");
  const int64_t out = w.size(0), in = w.size(1), kernel = w.size(2);
  const PhaseTaps taps = phase_taps(kernel, padding);
  const std::vector<int64_t> tap = tap_table(kernel, padding, taps);
  Tensor<T> p = Tensor<T>::empty({2 * out, in, taps.count});
  const int64_t rows = out * in, phase_stride = rows * taps.count;
  const T* src = w.data();
  T* dst = p.data();
  parallel_for_elements(
      rows,
      [&](int64_t begin, int64_t end) {
        if (has_fixed_rows(kernel, padding)) return phase_rows_fixed<T, 5, 2>(src, dst, begin, end, phase_stride);
        for (int64_t row = begin; row < end; ++row) {
          const T* from = src + row * kernel;
          for (int64_t r = 0; r < 2; ++r) {
            T* to = dst + r * phase_stride + row * taps.count;
            std::fill_n(to, taps.count, T(0));
            for (int64_t k = 0; k < kernel; ++k) to[tap[static_cast<std::size_t>(r * kernel + k)]] += from[k];
          }
        }
      },
      kernel);
  return record(p, "polyphase_weights", {w}, [kernel, padding](const Tensor<T>& g, const std::vector<bool>&) {
    return std::vector<Tensor<T>>{polyphase_weights_adjoint(g, kernel, padding)};
  });
}

template <typename T>
Tensor<T> polyphase_weights_adjoint(const Tensor<T>& g, int64_t kernel, int64_t padding) {
  check_weights(g, "polyphase_weights_adjoint");
  const PhaseTaps taps = phase_taps(kernel, padding);
  if (padding < 0 || g.size(0) % 2 != 0 || g.size(2) != taps.count) {
    throw std::invalid_argument("polyphase_weights_adjoint: " + shape_to_string(g.shape()) +
                                " is not a polyphase kernel of width " + std::to_string(kernel));
  }
  const int64_t out = g.size(0) / 2, in = g.size(1), rows = out * in, phase_stride = rows * taps.count;
  const std::vector<int64_t> tap = tap_table(kernel, padding, taps);
  Tensor<T> w = Tensor<T>::empty({out, in, kernel});
  const T* src = g.data();
  T* dst = w.data();
  parallel_for_elements(
      rows,
      [&](int64_t begin, int64_t end) {
        if (has_fixed_rows(kernel, padding)) return adjoint_rows_fixed<T, 5, 2>(src, dst, begin, end, phase_stride);
        for (int64_t row = begin; row < end; ++row) {
          const T* even = src + row * taps.count;
          const T* odd = even + phase_stride;
          T* to = dst + row * kernel;
          for (int64_t k = 0; k < kernel; ++k) {
            to[k] = even[tap[static_cast<std::size_t>(k)]] + odd[tap[static_cast<std::size_t>(kernel + k)]];
          }
        }
      },
      kernel);
  return record(w, "polyphase_weights_adjoint", {g}, [padding](const Tensor<T>& gw, const std::vector<bool>&) {
    return std::vector<Tensor<T>>{polyphase_weights(gw, padding)};
  });
}

template <typename T>
Tensor<T> conv1d_upsampled2(const Tensor<T>& x, const Tensor<T>& w, int64_t padding) {
  if (x.dim() != 3 || w.dim() != 3) throw std::invalid_argument("conv1d_upsampled2: input and weights must be 3-D");
  if (!polyphase_fits(w.size(2), padding, x.size(2))) {
    throw std::invalid_argument("conv1d_upsampled2: kernel " + std::to_string(w.size(2)) + " with padding " +
                                std::to_string(padding) + " over " + std::to_string(x.size(2)) +
                                " steps has no polyphase form");
  }
  const PhaseTaps taps = phase_taps(w.size(2), padding);
  const Tensor<T> phases = conv1d(x, polyphase_weights(w, padding), Conv1dOptions{1, -taps.first, 1, 1});
  // (B, 2 C_out, L) -> (B, 2, C_out L) -> (B, C_out L, 2) -> (B, C_out, 2 L): phase r of step s at 2s + r.
  const int64_t batch = x.size(0), out = w.size(0), length = phases.size(2);
  return reshape(transpose(reshape(phases, {batch, 2, out * length}), 1, 2), {batch, out, 2 * length});
}

template TensorF polyphase_weights(const TensorF&, int64_t);
template TensorD polyphase_weights(const TensorD&, int64_t);
template TensorF polyphase_weights_adjoint(const TensorF&, int64_t, int64_t);
template TensorD polyphase_weights_adjoint(const TensorD&, int64_t, int64_t);
template TensorF conv1d_upsampled2(const TensorF&, const TensorF&, int64_t);
template TensorD conv1d_upsampled2(const TensorD&, const TensorD&, int64_t);

}  // namespace motion
