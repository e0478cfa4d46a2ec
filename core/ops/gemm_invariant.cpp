#include "core/ops/gemm_invariant.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "core/parallel/thread_pool.h"

#if defined(__AVX2__) && defined(__FMA__)
#include <immintrin.h>
#define MOTION_INVARIANT_AVX2 1
#endif

namespace motion {
namespace {

thread_local bool invariant_active = false;

// The operand's element (row, col) of its logical matrix (gemm_block.h).
template <typename T>
T element(const GemmOperand<T>& op, int64_t row, int64_t col) {
  return op.column_major ? op.data[row + col * op.stride] : op.data[row * op.stride + col];
}

// The transpose of an operand: the same storage read the other way.
template <typename T>
GemmOperand<T> transposed(GemmOperand<T> op) {
  op.column_major = !op.column_major;
  return op;
}

// Where C's values go: element (i, j) at data[i * row_stride + j * column_stride].
template <typename T>
struct Output {
  T* data;
  int64_t row_stride, column_stride;
  T& at(int64_t i, int64_t j) const { return data[i * row_stride + j * column_stride]; }
};

// Products with fewer output columns than this (after the choice of roles) go to chains_product.
constexpr int64_t kMinLanes = 4;
// Rows of a register tile, k per packed block, columns per packed block.
constexpr int64_t kTileRows = 6, kDepthBlock = 256, kColumnBlock = 256;
// Products of at least this many flops go to more than one thread.
constexpr int64_t kMinFlopsPerChunk = 2'000'000;

// Eight rows' chains at a time, one output column after another: for products
// with one to three columns (a dense layer at batch 1-3), where lanes across
// columns would be mostly padding.
template <typename T>
void chains_product(int64_t m, int64_t n, int64_t k, const GemmOperand<T>& a, const GemmOperand<T>& b, Output<T> c,
                    bool accumulate) {
  constexpr int64_t kChains = 8;
  for (int64_t j = 0; j < n; ++j) {
    for (int64_t i0 = 0; i0 < m; i0 += kChains) {
      const int64_t rows = std::min(kChains, m - i0);
      T acc[kChains];
      for (int64_t r = 0; r < kChains; ++r) acc[r] = (accumulate && r < rows) ? c.at(i0 + r, j) : T(0);
      for (int64_t p = 0; p < k; ++p) {
        const T bp = element(b, p, j);
        for (int64_t r = 0; r < rows; ++r) acc[r] = std::fma(element(a, i0 + r, p), bp, acc[r]);
      }
      for (int64_t r = 0; r < rows; ++r) c.at(i0 + r, j) = acc[r];
    }
  }
}

// op(B)[p0, p0 + depth) x [j0, j0 + width) as one panel of `lanes` columns per
// row p (columns past `width` zero), for the tile kernels.
template <typename T>
void pack_panel(const GemmOperand<T>& b, int64_t p0, int64_t depth, int64_t j0, int64_t width, int64_t lanes,
                T* panel) {
  for (int64_t p = 0; p < depth; ++p) {
    T* row = panel + p * lanes;
    if (!b.column_major) {
      std::copy_n(b.data + (p0 + p) * b.stride + j0, width, row);
    } else {
      for (int64_t j = 0; j < width; ++j) row[j] = b.data[(p0 + p) + (j0 + j) * b.stride];
    }
    std::fill(row + width, row + lanes, T(0));
  }
}

// tile (kTileRows x Lanes, row-major) += the rows' A values times the panel, one
// fused multiply-add per element and step p, p in order. rows[r] points at
// A(i0 + r, p0); a_step is the distance between A(i, p) and A(i, p + 1).
template <int Lanes>
void tile_kernel(int64_t depth, const float* const* rows, int64_t a_step, const float* panel, float* tile) {
#ifdef MOTION_INVARIANT_AVX2
  constexpr int kVectors = Lanes / 8;
  __m256 acc[kTileRows][kVectors];
  for (int r = 0; r < kTileRows; ++r)
    for (int v = 0; v < kVectors; ++v) acc[r][v] = _mm256_loadu_ps(tile + r * Lanes + v * 8);
  const float* a0 = rows[0];
  const float* a1 = rows[1];
  const float* a2 = rows[2];
  const float* a3 = rows[3];
  const float* a4 = rows[4];
  const float* a5 = rows[5];
  for (int64_t p = 0; p < depth; ++p, panel += Lanes) {
    __m256 bv[kVectors];
    for (int v = 0; v < kVectors; ++v) bv[v] = _mm256_loadu_ps(panel + v * 8);
    const int64_t o = p * a_step;
    const __m256 w[kTileRows] = {_mm256_broadcast_ss(a0 + o), _mm256_broadcast_ss(a1 + o), _mm256_broadcast_ss(a2 + o),
                                 _mm256_broadcast_ss(a3 + o), _mm256_broadcast_ss(a4 + o), _mm256_broadcast_ss(a5 + o)};
    for (int r = 0; r < kTileRows; ++r)
      for (int v = 0; v < kVectors; ++v) acc[r][v] = _mm256_fmadd_ps(w[r], bv[v], acc[r][v]);
  }
  for (int r = 0; r < kTileRows; ++r)
    for (int v = 0; v < kVectors; ++v) _mm256_storeu_ps(tile + r * Lanes + v * 8, acc[r][v]);
#else
  for (int64_t p = 0; p < depth; ++p, panel += Lanes) {
    for (int r = 0; r < kTileRows; ++r) {
      const float w = rows[r][p * a_step];
      for (int j = 0; j < Lanes; ++j) tile[r * Lanes + j] = std::fma(w, panel[j], tile[r * Lanes + j]);
    }
  }
#endif
}

// C's tile at rows [i0, i0 + height) and columns [j0, j0 + width) through a
// kTileRows x Lanes buffer: loaded (or zero when `fresh`), the kernel, stored.
template <int Lanes>
void run_tile(int64_t i0, int64_t height, int64_t j0, int64_t width, int64_t p0, int64_t depth,
              const GemmOperand<float>& a, const float* panel, Output<float> c, bool fresh) {
  alignas(32) float tile[kTileRows * Lanes] = {};
  if (!fresh) {
    for (int64_t r = 0; r < height; ++r)
      for (int64_t j = 0; j < width; ++j) tile[r * Lanes + j] = c.at(i0 + r, j0 + j);
  }
  const float* rows[kTileRows];
  const int64_t row_step = a.column_major ? 1 : a.stride, a_step = a.column_major ? a.stride : 1;
  for (int64_t r = 0; r < kTileRows; ++r) {
    const int64_t i = i0 + std::min(r, height - 1);  // rows past the product repeat its last one (discarded)
    rows[r] = a.data + i * row_step + p0 * a_step;
  }
  tile_kernel<Lanes>(depth, rows, a_step, panel, tile);
  for (int64_t r = 0; r < height; ++r)
    for (int64_t j = 0; j < width; ++j) c.at(i0 + r, j0 + j) = tile[r * Lanes + j];
}

// Columns [j0, j0 + width) of C: per block of k, each panel of 16 columns (8
// for a last one of at most 8) packed once and run against every tile of rows.
void tiled_columns(int64_t m, int64_t k, const GemmOperand<float>& a, const GemmOperand<float>& b, Output<float> c,
                   bool accumulate, int64_t j0, int64_t width) {
  thread_local std::vector<float> panel;
  panel.resize(static_cast<std::size_t>(kDepthBlock * 16));
  for (int64_t jc = j0; jc < j0 + width; jc += kColumnBlock) {
    const int64_t block_width = std::min(kColumnBlock, j0 + width - jc);
    for (int64_t p0 = 0; p0 < k; p0 += kDepthBlock) {
      const int64_t depth = std::min(kDepthBlock, k - p0);
      const bool fresh = p0 == 0 && !accumulate;
      for (int64_t jp = jc; jp < jc + block_width; jp += 16) {
        const int64_t panel_width = std::min<int64_t>(16, jc + block_width - jp);
        const int64_t lanes = panel_width <= 8 ? 8 : 16;
        pack_panel(b, p0, depth, jp, panel_width, lanes, panel.data());
        for (int64_t i0 = 0; i0 < m; i0 += kTileRows) {
          const int64_t height = std::min(kTileRows, m - i0);
          if (lanes == 8)
            run_tile<8>(i0, height, jp, panel_width, p0, depth, a, panel.data(), c, fresh);
          else
            run_tile<16>(i0, height, jp, panel_width, p0, depth, a, panel.data(), c, fresh);
        }
      }
    }
  }
}

void tiled_product(int64_t m, int64_t n, int64_t k, const GemmOperand<float>& a, const GemmOperand<float>& b,
                   Output<float> c, bool accumulate) {
  const int64_t panels = (n + 15) / 16;
  const int64_t min_panels = std::max<int64_t>(1, kMinFlopsPerChunk / std::max<int64_t>(1, 2 * m * k * 16));
  parallel_for(panels, min_panels, [&](int64_t begin, int64_t end) {
    const int64_t j0 = begin * 16;
    tiled_columns(m, k, a, b, c, accumulate, j0, std::min(n, end * 16) - j0);
  });
}

}  // namespace

template <>
void gemm_batch_invariant<double>(int64_t m, int64_t n, int64_t k, GemmOperand<double> a, GemmOperand<double> b,
                                  double* c, int64_t c_row_stride, int64_t c_column_stride, bool accumulate) {
  chains_product<double>(m, n, k, a, b, {c, c_row_stride, c_column_stride}, accumulate);
}

template <>
void gemm_batch_invariant<float>(int64_t m, int64_t n, int64_t k, GemmOperand<float> a, GemmOperand<float> b, float* c,
                                 int64_t c_row_stride, int64_t c_column_stride, bool accumulate) {
  if (m == 0 || n == 0) return;
  // Lanes run across C's columns, whose operand is packed panel by panel: a
  // row-major op(B) packs by copies. A column-major op(B) beside a row-major
  // op(A) (a dense layer: x W^T) is the transposed product C^T = op(B)^T op(A)^T,
  // lanes across the batch and the weights' rows streamed as they lie.
  if (b.column_major && !a.column_major) {
    std::swap(m, n);
    std::swap(a, b);
    a = transposed(a);
    b = transposed(b);
    std::swap(c_row_stride, c_column_stride);
  }
  const Output<float> out{c, c_row_stride, c_column_stride};
  if (n < kMinLanes || k == 0) return chains_product<float>(m, n, k, a, b, out, accumulate);
  tiled_product(m, n, k, a, b, out, accumulate);
}

BatchInvariantGemm::BatchInvariantGemm() : previous_(invariant_active) { invariant_active = true; }
BatchInvariantGemm::~BatchInvariantGemm() { invariant_active = previous_; }

bool batch_invariant_gemm_active() { return invariant_active; }

}  // namespace motion
