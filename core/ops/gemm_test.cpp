// gemm() against a plain triple loop for every transposition, with and
// without accumulation, over shapes its threads split by rows and by columns,
// at 1, 2 and 3 threads. gemm_nt_narrow against the same loop, over shapes
// that exercise its 4 x 8 register blocks and every remainder, in float and
// double, and the same bits whatever the thread count. The GEMM timing counts
// calls and their busy wall time only while it is on, and two calls at once
// on two threads once.
#include "core/ops/gemm.h"

#include <gtest/gtest.h>

#include <chrono>
#include <random>
#include <thread>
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

TEST(GemmTimingTest, CountsCallsAndTheirWallTimeOnlyWhileOn) {
  const int threads = num_threads();
  set_num_threads(1);  // each call on its caller's thread
  const int64_t n = 256;
  std::mt19937_64 rng(6);
  const std::vector<float> a = random_values<float>(static_cast<std::size_t>(n * n), rng);
  std::vector<float> c(a.size());
  const auto product = [&](std::vector<float>& out) {
    gemm<float>(a.data(), n, n, false, a.data(), n, n, false, out.data(), false);
  };
  product(c);  // off: not counted
  set_gemm_timing(true);
  EXPECT_EQ(gemm_timing().calls, 0);
  const auto start = std::chrono::steady_clock::now();
  product(c);
  product(c);
  const auto wall =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - start).count();
  const GemmTiming two = gemm_timing();
  EXPECT_EQ(two.calls, 2);
  EXPECT_GT(two.busy_ns, 0);
  EXPECT_LE(two.busy_ns, wall);
  // Two threads' calls at once: the busy time is a union, at most the span of both.
  std::vector<float> other(a.size());
  const auto both_start = std::chrono::steady_clock::now();
  std::thread second([&] { product(other); });
  product(c);
  second.join();
  const auto both_wall =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - both_start).count();
  const GemmTiming four = gemm_timing();
  EXPECT_EQ(four.calls, 4);
  EXPECT_LE(four.busy_ns - two.busy_ns, both_wall);
  set_gemm_timing(false);
  product(c);
  EXPECT_EQ(gemm_timing().calls, 4);
  set_gemm_timing(true);  // on again: from zero
  EXPECT_EQ(gemm_timing().calls, 0);
  set_gemm_timing(false);
  set_num_threads(threads);
}

}  // namespace
}  // namespace motion
