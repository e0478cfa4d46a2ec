// One block of a GEMM on OpenBLAS's single-threaded kernels (internal to
// core/ops/gemm.cpp, whose threads each run one block).
#pragma once

#include <cstdint>

namespace motion {

// An operand: element (i, p) at data[i * row_stride + p] (row-major) or at
// data[i + p * column_stride] (column-major), with `stride` the one that is not 1.
template <typename T>
struct GemmOperand {
  const T* data;
  int64_t stride;
  bool column_major;
};

// C (rows x cols, row-major, row stride ldc) = A B  (+ C if accumulate), A
// rows x depth and B depth x cols: one call of cblas_sgemm / cblas_dgemm with
// OpenBLAS held to one thread, so the engine's own split over its threads
// decides the work of each (and with it the rounding of every value).
// OpenBLAS picks its kernels for the CPU at run time; its packing buffers
// come from a pool it allocates once.
template <typename T>
void gemm_block(int64_t rows, int64_t cols, int64_t depth, GemmOperand<T> a, GemmOperand<T> b, T* c, int64_t ldc,
                bool accumulate);

}  // namespace motion
