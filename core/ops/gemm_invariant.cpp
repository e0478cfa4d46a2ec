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
#if defined(__AVX512F__)
#define MOTION_INVARIANT_AVX512 1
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
#ifdef MOTION_INVARIANT_AVX512
constexpr int64_t kTileRows = 8;
#else
constexpr int64_t kTileRows = 6;
#endif
constexpr int64_t kMaxLanes = 32, kDepthBlock = 256, kColumnBlock = 256;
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

#ifdef MOTION_INVARIANT_AVX2
// The 8 x 8 block rows[r][0..8) transposed: out[q] holds rows[0..8)[q].
void transpose_8x8(const float* const* rows, __m256* out) {
  __m256 r[8], t[8];
  for (int i = 0; i < 8; ++i) r[i] = _mm256_loadu_ps(rows[i]);
  for (int i = 0; i < 8; i += 2) {
    t[i] = _mm256_unpacklo_ps(r[i], r[i + 1]);
    t[i + 1] = _mm256_unpackhi_ps(r[i], r[i + 1]);
  }
  for (int i = 0; i < 8; i += 4) {
    r[i] = _mm256_shuffle_ps(t[i], t[i + 2], _MM_SHUFFLE(1, 0, 1, 0));
    r[i + 1] = _mm256_shuffle_ps(t[i], t[i + 2], _MM_SHUFFLE(3, 2, 3, 2));
    r[i + 2] = _mm256_shuffle_ps(t[i + 1], t[i + 3], _MM_SHUFFLE(1, 0, 1, 0));
    r[i + 3] = _mm256_shuffle_ps(t[i + 1], t[i + 3], _MM_SHUFFLE(3, 2, 3, 2));
  }
  for (int i = 0; i < 4; ++i) {
    out[i] = _mm256_permute2f128_ps(r[i], r[i + 4], 0x20);
    out[i + 4] = _mm256_permute2f128_ps(r[i], r[i + 4], 0x31);
  }
}

// chains_product for a row-major op(A) and one to three columns: eight rows'
// chains in the lanes of one register, A read eight steps of k at a time and
// transposed in registers, the steps in order, the rest of k one by one.
void transposed_chains_product(int64_t m, int64_t n, int64_t k, const GemmOperand<float>& a,
                               const GemmOperand<float>& b, Output<float> c, bool accumulate) {
  constexpr int64_t kMaxColumns = 3;
  std::vector<float> bk(static_cast<std::size_t>(n * k));
  for (int64_t j = 0; j < n; ++j)
    for (int64_t p = 0; p < k; ++p) bk[static_cast<std::size_t>(j * k + p)] = element(b, p, j);
  int64_t i0 = 0;
  for (; i0 + 8 <= m; i0 += 8) {
    alignas(32) float lanes[kMaxColumns][8] = {};
    __m256 acc[kMaxColumns];
    for (int64_t j = 0; j < n; ++j) {
      for (int64_t r = 0; r < 8; ++r) lanes[j][r] = accumulate ? c.at(i0 + r, j) : 0.0F;
      acc[j] = _mm256_load_ps(lanes[j]);
    }
    const float* rows[8];
    for (int64_t r = 0; r < 8; ++r) rows[r] = a.data + (i0 + r) * a.stride;
    int64_t p = 0;
    for (; p + 8 <= k; p += 8) {
      __m256 columns[8];
      transpose_8x8(rows, columns);
      for (int64_t r = 0; r < 8; ++r) rows[r] += 8;
      for (int64_t j = 0; j < n; ++j)
        for (int q = 0; q < 8; ++q) acc[j] = _mm256_fmadd_ps(columns[q], _mm256_set1_ps(bk[j * k + p + q]), acc[j]);
    }
    for (int64_t j = 0; j < n; ++j) {
      _mm256_store_ps(lanes[j], acc[j]);
      for (int64_t r = 0; r < 8; ++r) {
        float s = lanes[j][r];
        for (int64_t q = p; q < k; ++q) s = std::fma(rows[r][q - p], bk[j * k + q], s);
        c.at(i0 + r, j) = s;
      }
    }
  }
  if (i0 < m) {
    const GemmOperand<float> rest{a.data + i0 * a.stride, a.stride, false};
    chains_product<float>(m - i0, n, k, rest, b, {&c.at(i0, 0), c.row_stride, c.column_stride}, accumulate);
  }
}
#endif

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

// One SIMD register's worth of lanes: loads, stores, a broadcast and the fused multiply-add.
#ifdef MOTION_INVARIANT_AVX2
struct Lanes8 {
  static constexpr int kWidth = 8;
  using Register = __m256;
  static Register zero() { return _mm256_setzero_ps(); }
  static Register load(const float* p) { return _mm256_loadu_ps(p); }
  static void store(float* p, Register v) { _mm256_storeu_ps(p, v); }
  static Register broadcast(const float* p) { return _mm256_broadcast_ss(p); }
  static Register fma(Register a, Register b, Register c) { return _mm256_fmadd_ps(a, b, c); }
};
#endif
#ifdef MOTION_INVARIANT_AVX512
struct Lanes16 {
  static constexpr int kWidth = 16;
  using Register = __m512;
  static Register zero() { return _mm512_setzero_ps(); }
  static Register load(const float* p) { return _mm512_loadu_ps(p); }
  static void store(float* p, Register v) { _mm512_storeu_ps(p, v); }
  static Register broadcast(const float* p) { return _mm512_set1_ps(*p); }
  static Register fma(Register a, Register b, Register c) { return _mm512_fmadd_ps(a, b, c); }
};
#endif

// Where a register tile lives while the kernel runs: row r at data + r * row_stride.
struct TileRows {
  float* data;
  int64_t row_stride;
};

// tile (kTileRows x Lanes) += the rows' A values times the panel, one fused
// multiply-add per element and step p, p in order; with Fresh the tile's
// old values are not read (the chains start at zero). rows[r] points at
// A(i0 + r, p0); A(i, p + 1) is `a_step` values after A(i, p) (1 when
// UnitStep: a row-major A). The panel's row p is at panel + p * panel_stride.
template <class L, int Vectors, bool UnitStep, bool Fresh>
void tile_kernel(int64_t depth, const float* const* rows, int64_t a_step, const float* panel, int64_t panel_stride,
                 TileRows tile) {
  if constexpr (UnitStep) a_step = 1;
  typename L::Register acc[kTileRows][Vectors];
  for (int r = 0; r < kTileRows; ++r)
    for (int v = 0; v < Vectors; ++v)
      acc[r][v] = Fresh ? L::zero() : L::load(tile.data + r * tile.row_stride + v * L::kWidth);
  const float* a[kTileRows];
  for (int r = 0; r < kTileRows; ++r) a[r] = rows[r];
  for (int64_t p = 0; p < depth; ++p, panel += panel_stride) {
    typename L::Register b[Vectors];
    for (int v = 0; v < Vectors; ++v) b[v] = L::load(panel + v * L::kWidth);
    for (int r = 0; r < kTileRows; ++r) {
      const typename L::Register w = L::broadcast(a[r]);
      a[r] += a_step;
      for (int v = 0; v < Vectors; ++v) acc[r][v] = L::fma(w, b[v], acc[r][v]);
    }
  }
  for (int r = 0; r < kTileRows; ++r)
    for (int v = 0; v < Vectors; ++v) L::store(tile.data + r * tile.row_stride + v * L::kWidth, acc[r][v]);
}

// The same without SIMD: std::fma, the same chain per value.
template <int Lanes>
void portable_tile_kernel(int64_t depth, const float* const* rows, int64_t a_step, const float* panel,
                          int64_t panel_stride, TileRows tile, bool fresh) {
  for (int r = 0; r < kTileRows; ++r)
    if (fresh) std::fill_n(tile.data + r * tile.row_stride, Lanes, 0.0F);
  for (int64_t p = 0; p < depth; ++p, panel += panel_stride) {
    for (int r = 0; r < kTileRows; ++r) {
      const float w = rows[r][p * a_step];
      float* out = tile.data + r * tile.row_stride;
      for (int j = 0; j < Lanes; ++j) out[j] = std::fma(w, panel[j], out[j]);
    }
  }
}

template <class L, int Vectors, bool UnitStep>
void tile_kernel_from(bool fresh, int64_t depth, const float* const* rows, int64_t a_step, const float* panel,
                      int64_t panel_stride, TileRows tile) {
  if (fresh) return tile_kernel<L, Vectors, UnitStep, true>(depth, rows, a_step, panel, panel_stride, tile);
  tile_kernel<L, Vectors, UnitStep, false>(depth, rows, a_step, panel, panel_stride, tile);
}

// The kernel for a panel of `Lanes` columns.
template <int Lanes>
void run_kernel(bool fresh, int64_t depth, const float* const* rows, int64_t a_step, const float* panel,
                int64_t panel_stride, TileRows tile) {
#if defined(MOTION_INVARIANT_AVX512)
  if constexpr (Lanes >= 16) {
    if (a_step == 1)
      return tile_kernel_from<Lanes16, Lanes / 16, true>(fresh, depth, rows, a_step, panel, panel_stride, tile);
    return tile_kernel_from<Lanes16, Lanes / 16, false>(fresh, depth, rows, a_step, panel, panel_stride, tile);
  }
#endif
#if defined(MOTION_INVARIANT_AVX2)
  if (a_step == 1)
    return tile_kernel_from<Lanes8, Lanes / 8, true>(fresh, depth, rows, a_step, panel, panel_stride, tile);
  return tile_kernel_from<Lanes8, Lanes / 8, false>(fresh, depth, rows, a_step, panel, panel_stride, tile);
#else
  portable_tile_kernel<Lanes>(depth, rows, a_step, panel, panel_stride, tile, fresh);
#endif
}

// op(B)'s block of rows [p0, p0 + depth) and columns [j0, j0 + width) as the kernels read it.
struct Panel {
  const float* data;
  int64_t stride;
};

// C's tile at rows [i0, i0 + height) and columns [j0, j0 + width): a whole
// tile of a row-major C is run in place; a partial one (or another layout)
// through a kTileRows x Lanes buffer, loaded unless `fresh`, then stored.
template <int Lanes>
void run_tile(int64_t i0, int64_t height, int64_t j0, int64_t width, int64_t p0, int64_t depth,
              const GemmOperand<float>& a, Panel panel, Output<float> c, bool fresh) {
  const float* rows[kTileRows];
  const int64_t row_step = a.column_major ? 1 : a.stride, a_step = a.column_major ? a.stride : 1;
  for (int64_t r = 0; r < kTileRows; ++r) {
    const int64_t i = i0 + std::min(r, height - 1);  // rows past the product repeat its last one (discarded)
    rows[r] = a.data + i * row_step + p0 * a_step;
  }
  if (height == kTileRows && width == Lanes && c.column_stride == 1) {
    return run_kernel<Lanes>(fresh, depth, rows, a_step, panel.data, panel.stride, {&c.at(i0, j0), c.row_stride});
  }
  alignas(64) float tile[kTileRows * Lanes] = {};
  if (!fresh) {
    for (int64_t r = 0; r < height; ++r)
      for (int64_t j = 0; j < width; ++j) tile[r * Lanes + j] = c.at(i0 + r, j0 + j);
  }
  run_kernel<Lanes>(fresh, depth, rows, a_step, panel.data, panel.stride, {tile, Lanes});
  for (int64_t r = 0; r < height; ++r)
    for (int64_t j = 0; j < width; ++j) c.at(i0 + r, j0 + j) = tile[r * Lanes + j];
}

// The panel width for `width` columns left: 32, 16 or 8 lanes.
int64_t panel_lanes(int64_t width) { return width > 16 ? kMaxLanes : width > 8 ? 16 : 8; }

// Columns [j0, j0 + width) of C: per block of k, each panel packed once and
// run against every tile of rows.
void tiled_columns(int64_t m, int64_t k, const GemmOperand<float>& a, const GemmOperand<float>& b, Output<float> c,
                   bool accumulate, int64_t j0, int64_t width) {
  thread_local std::vector<float> panel;
  panel.resize(static_cast<std::size_t>(kDepthBlock * kMaxLanes));
  for (int64_t jc = j0; jc < j0 + width; jc += kColumnBlock) {
    const int64_t block_width = std::min(kColumnBlock, j0 + width - jc);
    for (int64_t p0 = 0; p0 < k; p0 += kDepthBlock) {
      const int64_t depth = std::min(kDepthBlock, k - p0);
      const bool fresh = p0 == 0 && !accumulate;
      for (int64_t jp = jc; jp < jc + block_width;) {
        const int64_t lanes = panel_lanes(jc + block_width - jp);
        const int64_t panel_width = std::min(lanes, jc + block_width - jp);
        // A whole panel of a row-major op(B) is read where it lies; others are packed.
        Panel block{b.data + p0 * b.stride + jp, b.stride};
        if (b.column_major || panel_width < lanes) {
          pack_panel(b, p0, depth, jp, panel_width, lanes, panel.data());
          block = {panel.data(), lanes};
        }
        for (int64_t i0 = 0; i0 < m; i0 += kTileRows) {
          const int64_t height = std::min(kTileRows, m - i0);
          if (lanes == 8)
            run_tile<8>(i0, height, jp, panel_width, p0, depth, a, block, c, fresh);
          else if (lanes == 16)
            run_tile<16>(i0, height, jp, panel_width, p0, depth, a, block, c, fresh);
          else
            run_tile<kMaxLanes>(i0, height, jp, panel_width, p0, depth, a, block, c, fresh);
        }
        jp += panel_width;
      }
    }
  }
}

void tiled_product(int64_t m, int64_t n, int64_t k, const GemmOperand<float>& a, const GemmOperand<float>& b,
                   Output<float> c, bool accumulate) {
  const int64_t panels = (n + kMaxLanes - 1) / kMaxLanes;
  const int64_t min_panels = std::max<int64_t>(1, kMinFlopsPerChunk / std::max<int64_t>(1, 2 * m * k * kMaxLanes));
  parallel_for(panels, min_panels, [&](int64_t begin, int64_t end) {
    const int64_t j0 = begin * kMaxLanes;
    tiled_columns(m, k, a, b, c, accumulate, j0, std::min(n, end * kMaxLanes) - j0);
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
  if (n < kMinLanes || k == 0) {
#ifdef MOTION_INVARIANT_AVX2
    if (!a.column_major && k > 0) return transposed_chains_product(m, n, k, a, b, out, accumulate);
#endif
    return chains_product<float>(m, n, k, a, b, out, accumulate);
  }
  tiled_product(m, n, k, a, b, out, accumulate);
}

BatchInvariantGemm::BatchInvariantGemm() : previous_(invariant_active) { invariant_active = true; }
BatchInvariantGemm::~BatchInvariantGemm() { invariant_active = previous_; }

bool batch_invariant_gemm_active() { return invariant_active; }

}  // namespace motion
