// gemm_batch_invariant against its definition, bit for bit: each value one
// std::fma chain over k in order. Over every transposition, with and
// without accumulation, shapes with every remainder of its tiles and panels
// and more than one block of k, at 1, 2 and 3 threads; and gemm() inside and
// outside a BatchInvariantGemm.
#include "core/ops/gemm_invariant.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <thread>
#include <vector>

#include "core/ops/gemm.h"
#include "core/parallel/thread_pool.h"

namespace motion {
namespace {

std::vector<float> random_values(std::size_t count, std::mt19937_64& rng) {
  std::uniform_real_distribution<float> u(-1.0F, 1.0F);
  std::vector<float> v(count);
  for (float& x : v) x = u(rng);
  return v;
}

// The definition: c = c0 (or 0); c = fma(A(i, p), B(p, j), c) for p in order.
std::vector<float> chain_reference(const std::vector<float>& a, bool ta, const std::vector<float>& b, bool tb,
                                   const std::vector<float>& c0, int64_t m, int64_t k, int64_t n, bool accumulate) {
  std::vector<float> c(static_cast<std::size_t>(m * n));
  for (int64_t i = 0; i < m; ++i) {
    for (int64_t j = 0; j < n; ++j) {
      float s = accumulate ? c0[i * n + j] : 0.0F;
      for (int64_t p = 0; p < k; ++p) {
        const float x = ta ? a[p * m + i] : a[i * k + p];
        const float y = tb ? b[j * k + p] : b[p * n + j];
        s = std::fma(x, y, s);
      }
      c[i * n + j] = s;
    }
  }
  return c;
}

struct Shape {
  int64_t m, k, n;
};

void expect_bits_of_definition(const Shape& s, bool ta, bool tb, bool accumulate) {
  std::mt19937_64 rng(static_cast<uint64_t>(s.m * 7919 + s.k * 31 + s.n));
  const std::vector<float> a = random_values(static_cast<std::size_t>(s.m * s.k), rng);
  const std::vector<float> b = random_values(static_cast<std::size_t>(s.k * s.n), rng);
  const std::vector<float> c0 = random_values(static_cast<std::size_t>(s.m * s.n), rng);
  const std::vector<float> reference = chain_reference(a, ta, b, tb, c0, s.m, s.k, s.n, accumulate);
  std::vector<float> c = c0;
  {
    const BatchInvariantGemm invariant;
    gemm<float>(a.data(), ta ? s.k : s.m, ta ? s.m : s.k, ta, b.data(), tb ? s.n : s.k, tb ? s.k : s.n, tb, c.data(),
                accumulate);
  }
  for (std::size_t i = 0; i < c.size(); ++i) {
    ASSERT_EQ(std::memcmp(&c[i], &reference[i], sizeof(float)), 0)
        << "m " << s.m << " k " << s.k << " n " << s.n << " ta " << ta << " tb " << tb << " accumulate " << accumulate
        << " at " << i << ": " << c[i] << " against " << reference[i];
  }
}

TEST(GemmBatchInvariantTest, EveryValueIsItsFmaChainInOrder) {
  const std::vector<Shape> shapes = {{1, 5, 1},     {3, 7, 2},    {6, 9, 16},   {7, 300, 17}, {13, 257, 8},
                                     {48, 480, 32}, {5, 105, 40}, {40, 105, 5}, {192, 64, 9}, {20, 600, 300},
                                     {4, 3, 300},   {300, 3, 4},  {12, 0, 12}};
  for (const int threads : {1, 2, 3}) {
    set_num_threads(threads);
    for (const Shape& s : shapes)
      for (const bool ta : {false, true})
        for (const bool tb : {false, true})
          for (const bool accumulate : {false, true}) expect_bits_of_definition(s, ta, tb, accumulate);
  }
  set_num_threads(2);
}

// A column of a wide product is the same bits as the product of that column alone.
TEST(GemmBatchInvariantTest, AColumnDoesNotDependOnTheOthers) {
  std::mt19937_64 rng(5);
  const int64_t m = 96, k = 960, n = 70;
  const std::vector<float> a = random_values(static_cast<std::size_t>(m * k), rng);
  const std::vector<float> b = random_values(static_cast<std::size_t>(k * n), rng);
  std::vector<float> wide(static_cast<std::size_t>(m * n));
  const BatchInvariantGemm invariant;
  gemm<float>(a.data(), m, k, false, b.data(), k, n, false, wide.data(), false);
  for (const int64_t j : {int64_t{0}, int64_t{17}, n - 1}) {
    std::vector<float> column(static_cast<std::size_t>(k)), alone(static_cast<std::size_t>(m));
    for (int64_t p = 0; p < k; ++p) column[static_cast<std::size_t>(p)] = b[p * n + j];
    gemm<float>(a.data(), m, k, false, column.data(), k, 1, false, alone.data(), false);
    for (int64_t i = 0; i < m; ++i) ASSERT_EQ(alone[static_cast<std::size_t>(i)], wide[i * n + j]) << i << ", " << j;
  }
}

TEST(GemmBatchInvariantTest, TheScopeIsPerThreadAndNests) {
  EXPECT_FALSE(batch_invariant_gemm_active());
  {
    const BatchInvariantGemm outer;
    {
      const BatchInvariantGemm inner;
      EXPECT_TRUE(batch_invariant_gemm_active());
    }
    EXPECT_TRUE(batch_invariant_gemm_active());
    bool elsewhere = true;
    std::thread([&] { elsewhere = batch_invariant_gemm_active(); }).join();
    EXPECT_FALSE(elsewhere);
  }
  EXPECT_FALSE(batch_invariant_gemm_active());
}

}  // namespace
}  // namespace motion
