// gemm_nt_narrow against a plain triple loop, over shapes that exercise its
// 4 x 8 register blocks and every remainder, in float and double, and the
// same bits whatever the thread count.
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
