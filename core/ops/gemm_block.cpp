#include "core/ops/gemm_block.h"

#include <Eigen/Core>
#include <algorithm>
#include <vector>

namespace motion {
namespace {

template <typename T>
using Buffer = std::vector<T, Eigen::aligned_allocator<T>>;

// Eigen's blocking for a row-major destination (as its own products choose it:
// the transposed, column-major problem), pointing at this thread's buffers.
template <typename T>
class KeptBlocking : public Eigen::internal::level3_blocking<T, T> {
 public:
  KeptBlocking(int64_t rows, int64_t cols, int64_t depth) {
    Eigen::Index kc = depth, mc = cols, nc = rows;
    Eigen::internal::computeProductBlockingSizes<T, T, 1>(kc, mc, nc, Eigen::Index{1});
    this->m_kc = kc;
    this->m_mc = mc;
    this->m_nc = nc;
    thread_local Buffer<T> packed_a, packed_b;
    grow(packed_a, static_cast<std::size_t>(kc * mc));
    grow(packed_b, static_cast<std::size_t>(kc * nc));
    this->m_blockA = packed_a.data();
    this->m_blockB = packed_b.data();
  }

 private:
  static void grow(Buffer<T>& buffer, std::size_t size) {
    if (buffer.size() < size) buffer.resize(size);
  }
};

template <typename T, int AOrder, int BOrder>
void run_block(int64_t rows, int64_t cols, int64_t depth, GemmOperand<T> a, GemmOperand<T> b, T* c, int64_t ldc) {
  KeptBlocking<T> blocking(rows, cols, depth);
  Eigen::internal::general_matrix_matrix_product<Eigen::Index, T, AOrder, false, T, BOrder, false, Eigen::RowMajor,
                                                 1>::run(rows, cols, depth, a.data, a.stride, b.data, b.stride, c, 1,
                                                         ldc, T(1), blocking, nullptr);
}

}  // namespace

template <typename T>
void gemm_block(int64_t rows, int64_t cols, int64_t depth, GemmOperand<T> a, GemmOperand<T> b, T* c, int64_t ldc,
                bool accumulate) {
  if (!accumulate) {
    for (int64_t i = 0; i < rows; ++i) std::fill_n(c + i * ldc, cols, T(0));
  }
  if (depth == 0) return;
  constexpr int R = Eigen::RowMajor, C = Eigen::ColMajor;
  if (!a.column_major && !b.column_major) run_block<T, R, R>(rows, cols, depth, a, b, c, ldc);
  if (!a.column_major && b.column_major) run_block<T, R, C>(rows, cols, depth, a, b, c, ldc);
  if (a.column_major && !b.column_major) run_block<T, C, R>(rows, cols, depth, a, b, c, ldc);
  if (a.column_major && b.column_major) run_block<T, C, C>(rows, cols, depth, a, b, c, ldc);
}

template void gemm_block<float>(int64_t, int64_t, int64_t, GemmOperand<float>, GemmOperand<float>, float*, int64_t,
                                bool);
template void gemm_block<double>(int64_t, int64_t, int64_t, GemmOperand<double>, GemmOperand<double>, double*, int64_t,
                                 bool);

}  // namespace motion
