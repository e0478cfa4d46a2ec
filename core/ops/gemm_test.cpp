// gemm() against a plain triple loop for every transposition, with and
// without accumulation, over shapes its threads split by rows and by columns,
// at 1, 2 and 3 threads. gemm_nt_narrow against the same loop, over shapes
// that exercise its 4 x 8 register blocks and every remainder, in float and
// double, and the same bits whatever the thread count.
#include "core/ops/gemm.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "core/parallel/thread_pool.h"

namespace motion {
namespace {

template <typename T>
std::vector<T> random_values(std::size_t count, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<T> v(count);
  for (T& x : v) x = static_cast<T>(u(rng));
  return v;
}

template <typename T>
void expect_matches_reference(int64_t m, int64_t k, int64_t n, double tolerance) {
  std::mt19937_64 rng(static_cast<uint64_t>(m * 1000003 + k * 1009 + n));
  const std::vector<T> a = random_values<T>(static_cast<std::size_t>(m * k), rng);
  const std::vector<T> bt = random_values<T>(static_cast<std::size_t>(n * k), rng);
  std::vector<T> c(static_cast<std::size_t>(m * n), T(-7));
  gemm_nt_narrow<T>(a.data(), m, k, bt.data(), n, c.data());
  for (int64_t i = 0; i < m; ++i) {
    for (int64_t j = 0; j < n; ++j) {
      double reference = 0;
      for (int64_t p = 0; p < k; ++p)
        reference += static_cast<double>(a[i * k + p]) * static_cast<double>(bt[j * k + p]);
      ASSERT_NEAR(c[i * n + j], reference, tolerance * (1 + std::abs(reference)))
          << "m " << m << " k " << k << " n " << n << " at (" << i << ", " << j << ")";
    }
  }
}

// op(A) op(B) (+ the initial C when accumulating) by a triple loop in double.
template <typename T>
std::vector<double> reference_product(const std::vector<T>& a, bool ta, const std::vector<T>& b, bool tb,
                                      const std::vector<T>& c0, int64_t m, int64_t k, int64_t n, bool accumulate) {
  std::vector<double> c(static_cast<std::size_t>(m * n));
  for (int64_t i = 0; i < m; ++i) {
    for (int64_t j = 0; j < n; ++j) {
      double s = accumulate ? static_cast<double>(c0[i * n + j]) : 0.0;
      for (int64_t p = 0; p < k; ++p) {
        const double x = static_cast<double>(ta ? a[p * m + i] : a[i * k + p]);
        const double y = static_cast<double>(tb ? b[j * k + p] : b[p * n + j]);
        s += x * y;
      }
      c[i * n + j] = s;
    }
  }
  return c;
}

template <typename T>
void expect_gemm_matches_reference(int64_t m, int64_t k, int64_t n, bool ta, bool tb, bool accumulate,
                                   double tolerance) {
  std::mt19937_64 rng(static_cast<uint64_t>(m * 7919 + k * 31 + n));
  const std::vector<T> a = random_values<T>(static_cast<std::size_t>(m * k), rng);
  const std::vector<T> b = random_values<T>(static_cast<std::size_t>(k * n), rng);
  const std::vector<T> c0 = random_values<T>(static_cast<std::size_t>(m * n), rng);
  const std::vector<double> reference = reference_product(a, ta, b, tb, c0, m, k, n, accumulate);
  std::vector<T> c = c0;
  gemm<T>(a.data(), ta ? k : m, ta ? m : k, ta, b.data(), tb ? n : k, tb ? k : n, tb, c.data(), accumulate);
  for (std::size_t i = 0; i < c.size(); ++i) {
    ASSERT_NEAR(c[i], reference[i], tolerance * (1 + std::abs(reference[i])))
        << "m " << m << " k " << k << " n " << n << " ta " << ta << " tb " << tb << " acc " << accumulate << " threads "
        << num_threads() << " at " << i;
  }
}

TEST(GemmTest, MatchesTheReferenceSplitByRowsOrColumnsAtEveryThreadCount) {
  struct Case {
    int64_t m, k, n;
  };
  const int threads = num_threads();
  for (const int t : {1, 2, 3}) {
    set_num_threads(t);
    // Wide (split by columns, with a partial last group), tall (split by rows), small (one thread), empty k.
    for (const Case c : {Case{40, 300, 501}, Case{501, 300, 40}, Case{5, 7, 3}, Case{6, 0, 9}}) {
      for (const bool ta : {false, true})
        for (const bool tb : {false, true})
          for (const bool acc : {false, true}) {
            expect_gemm_matches_reference<float>(c.m, c.k, c.n, ta, tb, acc, 1e-5);
            expect_gemm_matches_reference<double>(c.m, c.k, c.n, ta, tb, acc, 1e-12);
          }
    }
  }
  set_num_threads(threads);
}

TEST(GemmNarrowTest, MatchesTheReferenceOverBlocksAndRemainders) {
  struct Case {
    int64_t m, k, n;
  };
  for (const Case c : {Case{1, 1, 1}, Case{3, 17, 5}, Case{4, 16, 8}, Case{5, 15, 9}, Case{13, 300, 11},
                       Case{192, 1920, 8}, Case{96, 960, 16}, Case{7, 1000, 33}, Case{8, 32, 0}}) {
    expect_matches_reference<float>(c.m, c.k, c.n, 1e-5);
    expect_matches_reference<double>(c.m, c.k, c.n, 1e-12);
  }
}

TEST(GemmNarrowTest, SameBitsWhateverTheThreadCount) {
  const int64_t m = 2003, k = 4000, n = 13;  // many chunks of row blocks, and a partial last block
  std::mt19937_64 rng(5);
  const std::vector<float> a = random_values<float>(static_cast<std::size_t>(m * k), rng);
  const std::vector<float> bt = random_values<float>(static_cast<std::size_t>(n * k), rng);
  const int threads = num_threads();
  std::vector<float> one(static_cast<std::size_t>(m * n)), two(one.size());
  set_num_threads(1);
  gemm_nt_narrow<float>(a.data(), m, k, bt.data(), n, one.data());
  set_num_threads(2);
  gemm_nt_narrow<float>(a.data(), m, k, bt.data(), n, two.data());
  set_num_threads(threads);
  EXPECT_EQ(one, two);
}

}  // namespace
}  // namespace motion
