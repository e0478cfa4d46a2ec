// Threaded GEMM on raw row-major buffers (internal to the ops).
#pragma once

#include <cstdint>

namespace motion {

// C (m x n, row-major, leading dimension n) = op(A) op(B)  (+ C if accumulate).
// A is stored as a_rows x a_cols, B as b_rows x b_cols, both row-major.
// The rows or the columns of C (whichever makes the threads copy less of the
// operands) are split over the engine's threads; the split depends only on
// the shapes and the thread count, so results are deterministic for both.
// While a BatchInvariantGemm is alive on the calling thread, the product is
// gemm_batch_invariant's instead (gemm_invariant.h): every value then depends
// only on its row of op(A) and its column of op(B).
template <typename T>
void gemm(const T* a, int64_t a_rows, int64_t a_cols, bool transpose_a, const T* b, int64_t b_rows, int64_t b_cols,
          bool transpose_b, T* c, bool accumulate);

// C (m x n, row-major) = A Bt^T with A (m x k) and Bt (n x k) both row-major:
// every output is a dot product of two contiguous rows along k. For narrow
// products (n up to a few dozen: a convolution over one short sequence, with
// Bt its im2row patches), where it is about twice as fast as gemm() on this
// machine's AVX-512: A (the weights, up to megabytes) is streamed once and
// never packed, and each step of 16 lanes does 32 FMAs for 12 loads.
// Register blocks of 4 rows x 8 columns, fixed by m and n alone (threads
// take whole blocks), so every value is the same whatever the thread count.
template <typename T>
void gemm_nt_narrow(const T* a, int64_t m, int64_t k, const T* bt, int64_t n, T* c);

// The floating-point operations (2 m n k per product) of every gemm() and
// gemm_nt_narrow() call in this process so far: what the benchmarks report
// as each case's GEMM work.
int64_t gemm_flops_counted();

// While `on`, the process measures the wall time during which at least one
// gemm() or gemm_nt_narrow() call runs (two calls at once on two threads
// count once) and the calls' number; off (the default) costs one relaxed
// load per call. For the benchmarks' split of a case's time into GEMM and
// the rest.
void set_gemm_timing(bool on);
struct GemmTiming {
  int64_t busy_ns = 0;  // wall time with a GEMM running, since timing was turned on
  int64_t calls = 0;
};
GemmTiming gemm_timing();

}  // namespace motion
