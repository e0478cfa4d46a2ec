// Threaded GEMM on raw row-major buffers (internal to the ops).
#pragma once

#include <cstdint>

namespace motion {

// C (m x n, row-major, leading dimension n) = op(A) op(B)  (+ C if accumulate).
// A is stored as a_rows x a_cols, B as b_rows x b_cols, both row-major.
// The rows of C are split over the engine's threads; each row's value does
// not depend on the split.
template <typename T>
void gemm(const T* a, int64_t a_rows, int64_t a_cols, bool transpose_a, const T* b, int64_t b_rows, int64_t b_cols,
          bool transpose_b, T* c, bool accumulate);

}  // namespace motion
