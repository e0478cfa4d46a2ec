#include "core/ops/gemm.h"

#include <Eigen/Core>

#include "core/parallel/thread_pool.h"

namespace motion {
namespace {

template <typename T>
using RowMatrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Rows per thread chunk: enough work per chunk to be worth a wake-up.
int64_t min_rows_per_chunk(int64_t k, int64_t n) {
  const int64_t flops_per_row = 2 * k * n;
  constexpr int64_t kMinFlops = 2'000'000;
  return std::max<int64_t>(1, kMinFlops / std::max<int64_t>(1, flops_per_row));
}

}  // namespace

template <typename T>
void gemm(const T* a, int64_t a_rows, int64_t a_cols, bool transpose_a, const T* b, int64_t b_rows, int64_t b_cols,
          bool transpose_b, T* c, bool accumulate) {
  using Map = Eigen::Map<const RowMatrix<T>>;
  const Map A(a, a_rows, a_cols);
  const Map B(b, b_rows, b_cols);
  const int64_t m = transpose_a ? a_cols : a_rows;
  const int64_t k = transpose_a ? a_rows : a_cols;
  const int64_t n = transpose_b ? b_rows : b_cols;
  Eigen::Map<RowMatrix<T>> C(c, m, n);
  if (k == 0) {
    if (!accumulate) C.setZero();
    return;
  }
  parallel_for(m, min_rows_per_chunk(k, n), [&](int64_t begin, int64_t end) {
    const int64_t rows = end - begin;
    auto c_rows = C.middleRows(begin, rows);
    // op(A).middleRows(begin, rows)
    if (!transpose_a && !transpose_b) {
      if (accumulate)
        c_rows.noalias() += A.middleRows(begin, rows) * B;
      else
        c_rows.noalias() = A.middleRows(begin, rows) * B;
    } else if (!transpose_a && transpose_b) {
      if (accumulate)
        c_rows.noalias() += A.middleRows(begin, rows) * B.transpose();
      else
        c_rows.noalias() = A.middleRows(begin, rows) * B.transpose();
    } else if (transpose_a && !transpose_b) {
      if (accumulate)
        c_rows.noalias() += A.middleCols(begin, rows).transpose() * B;
      else
        c_rows.noalias() = A.middleCols(begin, rows).transpose() * B;
    } else {
      if (accumulate)
        c_rows.noalias() += A.middleCols(begin, rows).transpose() * B.transpose();
      else
        c_rows.noalias() = A.middleCols(begin, rows).transpose() * B.transpose();
    }
  });
}

template void gemm<float>(const float*, int64_t, int64_t, bool, const float*, int64_t, int64_t, bool, float*, bool);
template void gemm<double>(const double*, int64_t, int64_t, bool, const double*, int64_t, int64_t, bool, double*, bool);

}  // namespace motion
