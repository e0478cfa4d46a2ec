#include "core/ops/gemm.h"

#include <Eigen/Core>
#include <atomic>
#include <chrono>
#include <mutex>

#include "core/ops/gemm_block.h"
#include "core/ops/gemm_invariant.h"
#include "core/parallel/thread_pool.h"

namespace motion {
namespace {

template <typename T>
using RowMatrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

std::atomic<int64_t> flops_counted{0};

void count_flops(int64_t m, int64_t k, int64_t n) { flops_counted.fetch_add(2 * m * k * n, std::memory_order_relaxed); }

// The GEMM busy time of set_gemm_timing: the calls running now, since when.
std::atomic<bool> timing_on{false};
std::mutex timing_mutex;
int running_calls = 0;
std::chrono::steady_clock::time_point busy_since;
GemmTiming timing;

// Counts one call's span into the busy time while timing is on.
class BusyWhileGemm {
 public:
  BusyWhileGemm() : on_(timing_on.load(std::memory_order_relaxed)) {
    if (!on_) return;
    std::lock_guard lock(timing_mutex);
    ++timing.calls;
    if (running_calls++ == 0) busy_since = std::chrono::steady_clock::now();
  }
  ~BusyWhileGemm() {
    if (!on_) return;
    std::lock_guard lock(timing_mutex);
    if (--running_calls == 0)
      timing.busy_ns +=
          std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - busy_since).count();
  }
  BusyWhileGemm(const BusyWhileGemm&) = delete;
  BusyWhileGemm& operator=(const BusyWhileGemm&) = delete;

 private:
  bool on_;
};

// Products of at least this many flops go to more than one thread.
constexpr int64_t kMinFlopsPerChunk = 2'000'000;

// Columns of C are handed to threads in whole groups of this many, so every
// chunk but the last fills Eigen's register blocks.
constexpr int64_t kColumnGroup = 16;

// Products with fewer rows or columns than this are matrix-vector-like:
// Eigen's own product (which takes its GEMV kernels for them) splits by rows.
constexpr int64_t kMinBlockedSide = 8;

// op(M): M itself or its transpose, as an Eigen expression.
template <typename M, typename F>
void with_op(const M& matrix, bool transpose, F&& f) {
  if (transpose)
    f(matrix.transpose());
  else
    f(matrix);
}

template <typename Dst, typename Lhs, typename Rhs>
void assign_product(Dst&& dst, const Lhs& lhs, const Rhs& rhs, bool accumulate) {
  if (accumulate)
    dst.noalias() += lhs * rhs;
  else
    dst.noalias() = lhs * rhs;
}

template <typename T>
void thin_product(const T* a, int64_t a_rows, int64_t a_cols, bool ta, const T* b, int64_t b_rows, int64_t b_cols,
                  bool tb, T* c, bool accumulate) {
  using Map = Eigen::Map<const RowMatrix<T>>;
  const Map A(a, a_rows, a_cols);
  const Map B(b, b_rows, b_cols);
  const int64_t m = ta ? a_cols : a_rows, k = ta ? a_rows : a_cols, n = tb ? b_rows : b_cols;
  Eigen::Map<RowMatrix<T>> C(c, m, n);
  with_op(A, ta, [&](const auto& op_a) {
    with_op(B, tb, [&](const auto& op_b) {
      parallel_for(m, std::max<int64_t>(1, kMinFlopsPerChunk / std::max<int64_t>(1, 2 * k * n)),
                   [&](int64_t i, int64_t j) {
                     assign_product(C.middleRows(i, j - i), op_a.middleRows(i, j - i), op_b, accumulate);
                   });
    });
  });
}

// op(A) from row `first` on, op(B) from column `first` on.
template <typename T>
GemmOperand<T> from_row(GemmOperand<T> a, int64_t first) {
  a.data += a.column_major ? first : first * a.stride;
  return a;
}
template <typename T>
GemmOperand<T> from_column(GemmOperand<T> b, int64_t first) {
  b.data += b.column_major ? first * b.stride : first;
  return b;
}

// C (m x n) = op(A) op(B) with the threads splitting the rows of C (each
// packs all of op(B)) or its columns (each packs all of op(A)): whichever
// copies less.
template <typename T>
void split_product(int64_t m, int64_t k, int64_t n, GemmOperand<T> a, GemmOperand<T> b, T* c, bool accumulate) {
  if (n > m) {
    const int64_t groups = (n + kColumnGroup - 1) / kColumnGroup;
    const int64_t min_groups = std::max<int64_t>(1, kMinFlopsPerChunk / std::max<int64_t>(1, 2 * k * m * kColumnGroup));
    parallel_for(groups, min_groups, [&](int64_t begin, int64_t end) {
      const int64_t first = begin * kColumnGroup, columns = std::min(n, end * kColumnGroup) - first;
      gemm_block(m, columns, k, a, from_column(b, first), c + first, n, accumulate);
    });
  } else {
    const int64_t min_rows = std::max<int64_t>(1, kMinFlopsPerChunk / std::max<int64_t>(1, 2 * k * n));
    parallel_for(m, min_rows, [&](int64_t begin, int64_t end) {
      gemm_block(end - begin, n, k, from_row(a, begin), b, c + begin * n, n, accumulate);
    });
  }
}

// One R x C block of C = A Bt^T: lanes of one SIMD register accumulate
// along k, then a horizontal sum and the scalar tail. Every instantiation does
// the same operations per output, in the same order.
template <typename T, int R, int C>
void narrow_block(const T* a, int64_t k, const T* bt, int64_t n, T* c) {
  constexpr int kLanes = 64 / static_cast<int>(sizeof(T));  // one AVX-512 register
  using Lanes = Eigen::Array<T, kLanes, 1>;
  using LanesMap = Eigen::Map<const Lanes>;
  Lanes acc[R][C];
  for (int i = 0; i < R; ++i)
    for (int j = 0; j < C; ++j) acc[i][j].setZero();
  int64_t p = 0;
  for (; p + kLanes <= k; p += kLanes) {
    Lanes x[C];
    for (int j = 0; j < C; ++j) x[j] = LanesMap(bt + j * k + p);
    for (int i = 0; i < R; ++i) {
      const Lanes w = LanesMap(a + i * k + p);
      for (int j = 0; j < C; ++j) acc[i][j] += w * x[j];
    }
  }
  for (int i = 0; i < R; ++i) {
    for (int j = 0; j < C; ++j) {
      // The lanes summed in index order (a plain loop: GCC 12 warns about its own AVX-512 reduction of doubles).
      alignas(64) T lanes[kLanes];
      Eigen::Map<Lanes, Eigen::Aligned64> view(lanes);
      view = acc[i][j];
      T s = 0;
      for (int lane = 0; lane < kLanes; ++lane) s += lanes[lane];
      for (int64_t q = p; q < k; ++q) s += a[i * k + q] * bt[j * k + q];
      c[i * n + j] = s;
    }
  }
}

constexpr int kNarrowRows = 4, kNarrowColumns = 8;

// Rows [row, row + R) of C: whole column blocks, then the remaining columns one by one.
template <typename T, int R>
void narrow_rows(const T* a, int64_t k, const T* bt, int64_t n, T* c) {
  int64_t j = 0;
  for (; j + kNarrowColumns <= n; j += kNarrowColumns) narrow_block<T, R, kNarrowColumns>(a, k, bt + j * k, n, c + j);
  for (; j < n; ++j) narrow_block<T, R, 1>(a, k, bt + j * k, n, c + j);
}

}  // namespace

template <typename T>
void gemm_nt_narrow(const T* a, int64_t m, int64_t k, const T* bt, int64_t n, T* c) {
  count_flops(m, k, n);
  const BusyWhileGemm busy;
  const int64_t blocks = (m + kNarrowRows - 1) / kNarrowRows;
  // A narrow product is a few MFLOP: splitting it costs more in wake-ups than it saves (measured at batch 1).
  constexpr int64_t kMinFlopsPerChunk = 16'000'000;
  const int64_t min_blocks = std::max<int64_t>(1, kMinFlopsPerChunk / std::max<int64_t>(1, 2 * k * n * kNarrowRows));
  parallel_for(blocks, min_blocks, [&](int64_t begin, int64_t end) {
    for (int64_t block = begin; block < end; ++block) {
      const int64_t row = block * kNarrowRows;
      if (row + kNarrowRows <= m) {
        narrow_rows<T, kNarrowRows>(a + row * k, k, bt, n, c + row * n);
      } else {
        for (int64_t r = row; r < m; ++r) narrow_rows<T, 1>(a + r * k, k, bt, n, c + r * n);
      }
    }
  });
}

template void gemm_nt_narrow<float>(const float*, int64_t, int64_t, const float*, int64_t, float*);
template void gemm_nt_narrow<double>(const double*, int64_t, int64_t, const double*, int64_t, double*);

template <typename T>
void gemm(const T* a, int64_t a_rows, int64_t a_cols, bool transpose_a, const T* b, int64_t b_rows, int64_t b_cols,
          bool transpose_b, T* c, bool accumulate) {
  const int64_t m = transpose_a ? a_cols : a_rows;
  const int64_t k = transpose_a ? a_rows : a_cols;
  const int64_t n = transpose_b ? b_rows : b_cols;
  count_flops(m, k, n);
  const BusyWhileGemm busy;
  if (uses_batch_invariant_gemm<T>()) {
    gemm_batch_invariant<T>(m, n, k, {a, a_cols, transpose_a}, {b, b_cols, transpose_b}, c, n, 1, accumulate);
    return;
  }
  if (m < kMinBlockedSide || n < kMinBlockedSide || k == 0) {
    thin_product(a, a_rows, a_cols, transpose_a, b, b_rows, b_cols, transpose_b, c, accumulate);
    return;
  }
  // op(M) of a row-major M is M itself, or its transpose: column-major with the same stride.
  split_product<T>(m, k, n, {a, a_cols, transpose_a}, {b, b_cols, transpose_b}, c, accumulate);
}

template void gemm<float>(const float*, int64_t, int64_t, bool, const float*, int64_t, int64_t, bool, float*, bool);
template void gemm<double>(const double*, int64_t, int64_t, bool, const double*, int64_t, int64_t, bool, double*, bool);

int64_t gemm_flops_counted() { return flops_counted.load(std::memory_order_relaxed); }

void set_gemm_timing(bool on) {
  std::lock_guard lock(timing_mutex);
  if (on && !timing_on.load(std::memory_order_relaxed)) timing = {};
  timing_on.store(on, std::memory_order_relaxed);
}

GemmTiming gemm_timing() {
  std::lock_guard lock(timing_mutex);
  return timing;
}

}  // namespace motion
