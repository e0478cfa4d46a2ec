// gemm_block against a triple loop: both storage orders of each operand, a
// block inside a wider C (row stride above its width, the cells around it
// untouched), with and without accumulation (without, C's old values are
// never read: NaN there does not leak), and sizes that grow and shrink
// between calls, from several threads at once.
#include "core/ops/gemm_block.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <thread>
#include <vector>

namespace motion {
namespace {

void expect_block_matches_reference(int64_t rows, int64_t cols, int64_t depth, bool a_cm, bool b_cm, bool accumulate) {
  std::mt19937_64 rng(static_cast<uint64_t>(rows * 131 + cols * 17 + depth));
  std::uniform_real_distribution<double> u(-1, 1);
  const int64_t lda = a_cm ? rows + 3 : depth + 2, ldb = b_cm ? depth + 1 : cols + 5, ldc = cols + 4;
  std::vector<double> a(static_cast<std::size_t>((a_cm ? depth : rows) * lda));
  std::vector<double> b(static_cast<std::size_t>((b_cm ? cols : depth) * ldb));
  std::vector<double> c(static_cast<std::size_t>((rows + 1) * ldc));
  for (double& x : a) x = u(rng);
  for (double& x : b) x = u(rng);
  for (double& x : c) x = accumulate ? u(rng) : std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> before = c;
  gemm_block<double>(rows, cols, depth, {a.data(), lda, a_cm}, {b.data(), ldb, b_cm}, c.data(), ldc, accumulate);
  for (int64_t i = 0; i <= rows; ++i) {
    for (int64_t j = 0; j < ldc; ++j) {
      const std::size_t at = static_cast<std::size_t>(i * ldc + j);
      if (i == rows || j >= cols) {
        ASSERT_TRUE(c[at] == before[at] || (std::isnan(c[at]) && std::isnan(before[at])))
            << "outside the block at (" << i << ", " << j << ")";
        continue;
      }
      double s = accumulate ? before[at] : 0.0;
      for (int64_t p = 0; p < depth; ++p) {
        s += a[static_cast<std::size_t>(a_cm ? i + p * lda : i * lda + p)] *
             b[static_cast<std::size_t>(b_cm ? p + j * ldb : p * ldb + j)];
      }
      ASSERT_NEAR(c[at], s, 1e-12 * (1 + std::abs(s)))
          << "(" << i << ", " << j << ") a_cm " << a_cm << " b_cm " << b_cm;
    }
  }
}

TEST(GemmBlockTest, MatchesTheReferenceForEveryStorageOrder) {
  struct Case {
    int64_t rows, cols, depth;
  };
  for (const Case s : {Case{9, 13, 7}, Case{200, 64, 300}, Case{33, 150, 520}, Case{8, 8, 1}, Case{5, 6, 0}}) {
    for (const bool a_cm : {false, true})
      for (const bool b_cm : {false, true})
        for (const bool acc : {false, true}) expect_block_matches_reference(s.rows, s.cols, s.depth, a_cm, b_cm, acc);
  }
}

TEST(GemmBlockTest, ConcurrentCallsFromSeveralThreadsEachGetTheirOwnResult) {
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([t] {
      for (int round = 0; round < 5; ++round)
        expect_block_matches_reference(40 + 7 * t, 70 + round, 90 + t, t % 2, false, false);
    });
  }
  for (std::thread& thread : threads) thread.join();
}

}  // namespace
}  // namespace motion
