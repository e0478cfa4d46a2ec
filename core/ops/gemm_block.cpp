#include "core/ops/gemm_block.h"

#include <cblas.h>

#include <algorithm>
#include <initializer_list>
#include <limits>
#include <stdexcept>
#include <string>

namespace motion {
namespace {

// OpenBLAS's pthread build starts with one thread per core for every call.
// The engine's threads already split each product; OpenBLAS runs each block
// in the calling thread (its locks keep concurrent calls apart).
void hold_openblas_to_one_thread() {
  static const bool held = [] {
    openblas_set_num_threads(1);
    return true;
  }();
  (void)held;
}

// BLAS takes dimensions and leading dimensions as 32-bit ints.
void check_fits_blas_int(std::initializer_list<int64_t> values) {
  for (const int64_t v : values) {
    if (v > std::numeric_limits<blasint>::max()) {
      throw std::length_error("gemm: a dimension or stride of " + std::to_string(v) + " exceeds BLAS's limit of " +
                              std::to_string(std::numeric_limits<blasint>::max()));
    }
  }
}

// A row-major operand is op = NoTrans; a column-major one is the row-major
// storage of its transpose, so op = Trans with the same leading dimension.
CBLAS_TRANSPOSE transpose_of(bool column_major) { return column_major ? CblasTrans : CblasNoTrans; }

void call_gemm(int64_t m, int64_t n, int64_t k, GemmOperand<float> a, GemmOperand<float> b, float* c, int64_t ldc,
               float beta) {
  cblas_sgemm(CblasRowMajor, transpose_of(a.column_major), transpose_of(b.column_major), static_cast<blasint>(m),
              static_cast<blasint>(n), static_cast<blasint>(k), 1.0F, a.data, static_cast<blasint>(a.stride), b.data,
              static_cast<blasint>(b.stride), beta, c, static_cast<blasint>(ldc));
}

void call_gemm(int64_t m, int64_t n, int64_t k, GemmOperand<double> a, GemmOperand<double> b, double* c, int64_t ldc,
               double beta) {
  cblas_dgemm(CblasRowMajor, transpose_of(a.column_major), transpose_of(b.column_major), static_cast<blasint>(m),
              static_cast<blasint>(n), static_cast<blasint>(k), 1.0, a.data, static_cast<blasint>(a.stride), b.data,
              static_cast<blasint>(b.stride), beta, c, static_cast<blasint>(ldc));
}

}  // namespace

template <typename T>
void gemm_block(int64_t rows, int64_t cols, int64_t depth, GemmOperand<T> a, GemmOperand<T> b, T* c, int64_t ldc,
                bool accumulate) {
  if (rows == 0 || cols == 0) return;
  if (depth == 0) {
    if (!accumulate) {
      for (int64_t i = 0; i < rows; ++i) std::fill_n(c + i * ldc, cols, T(0));
    }
    return;
  }
  check_fits_blas_int({rows, cols, depth, a.stride, b.stride, ldc});
  hold_openblas_to_one_thread();
  call_gemm(rows, cols, depth, a, b, c, ldc, accumulate ? T(1) : T(0));
}

template void gemm_block<float>(int64_t, int64_t, int64_t, GemmOperand<float>, GemmOperand<float>, float*, int64_t,
                                bool);
template void gemm_block<double>(int64_t, int64_t, int64_t, GemmOperand<double>, GemmOperand<double>, double*, int64_t,
                                 bool);

}  // namespace motion
