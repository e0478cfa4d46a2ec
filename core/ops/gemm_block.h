// One block of a GEMM on Eigen's packing and register kernels, with packing
// buffers that each thread keeps (internal to core/ops/gemm.cpp).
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
// rows x depth and B depth x cols. Eigen's GEMM allocates its packing buffers
// on every call; above the stack limit they come from malloc, whose pages
// the C library returns to the kernel and faults in again call after call
// (about a third of a generator step at batch 64, measured with perf). Here
// each thread packs into buffers it keeps and grows, never shrinks.
template <typename T>
void gemm_block(int64_t rows, int64_t cols, int64_t depth, GemmOperand<T> a, GemmOperand<T> b, T* c, int64_t ldc,
                bool accumulate);

}  // namespace motion
