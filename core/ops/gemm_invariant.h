// A batch-invariant GEMM (internal to the ops): every value of C is one
// chain of fused multiply-adds over k in order,
//   c = 0 (or C's value when accumulating);  for p = 0..k-1: c = fma(A(i, p), B(p, j), c)
// so it depends only on row i of op(A) and column j of op(B), never on the
// product's other rows and columns, its size, the register tile that
// computed it or the split over threads. A motion generated (or a sequence
// classified) in a batch of any size is then bit-identical to the same one
// run alone. The kernels vectorise across output columns (or rows), never
// along k, and pad partial tiles with zeros, which touch no other value.
#pragma once

#include <cstdint>

#include "core/ops/gemm_block.h"

namespace motion {

// C (m x n; element (i, j) at c[i * c_row_stride + j * c_column_stride]) = op(A) op(B)
// (+ C if accumulate), op(A) m x k and op(B) k x n as GemmOperand (gemm_block.h).
template <typename T>
void gemm_batch_invariant(int64_t m, int64_t n, int64_t k, GemmOperand<T> a, GemmOperand<T> b, T* c,
                          int64_t c_row_stride, int64_t c_column_stride, bool accumulate);

// Whether float products use gemm_batch_invariant everywhere, not only inside
// a BatchInvariantGemm: in AVX-512 builds, where its tiles of 8 x 32 lanes
// run at about twice the speed of Debian's OpenBLAS 0.3.21 on the project's
// machine (docs/benchmarks.md, "The batch-invariant GEMM for training").
#ifdef __AVX512F__
inline constexpr bool kInvariantFloatGemmEverywhere = true;
#else
inline constexpr bool kInvariantFloatGemmEverywhere = false;
#endif

// While one is alive, gemm() calls made on this thread (core/ops/gemm.h) use
// gemm_batch_invariant, and conv1d does not take the narrow kernel. Servers
// hold one around every inference request, batched or not. Nests.
class BatchInvariantGemm {
 public:
  BatchInvariantGemm();
  ~BatchInvariantGemm();
  BatchInvariantGemm(const BatchInvariantGemm&) = delete;
  BatchInvariantGemm& operator=(const BatchInvariantGemm&) = delete;

 private:
  bool previous_;
};

// Whether a BatchInvariantGemm is alive on this thread.
bool batch_invariant_gemm_active();

// Whether products of T on this thread use gemm_batch_invariant: floats in an
// AVX-512 build (kInvariantFloatGemmEverywhere), else inside a BatchInvariantGemm.
template <typename T>
bool uses_batch_invariant_gemm() {
  return batch_invariant_gemm_active() || (kInvariantFloatGemmEverywhere && sizeof(T) == sizeof(float));
}

}  // namespace motion
