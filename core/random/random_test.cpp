// The project's portable random draws: fixed sequences for a seed, the
// right moments, independent sub-streams.
#include "core/random/random.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

namespace motion {
namespace {

TEST(RandomTest, SameSeedSameSequenceOtherSeedOtherSequence) {
  RandomStream a(42), b(42), c(43);
  bool any_difference = false;
  for (int i = 0; i < 100; ++i) {
    const uint64_t x = a.next();
    EXPECT_EQ(x, b.next());
    any_difference |= x != c.next();
  }
  EXPECT_TRUE(any_difference);
}

TEST(RandomTest, RawEngineOutputIsTheStandardsMt19937_64) {
  // The 10000th output of a default-seeded std::mt19937_64 is fixed by the standard.
  RandomStream r(5489u);
  for (int i = 0; i < 9999; ++i) r.next();
  EXPECT_EQ(r.next(), 9981545732273789042ull);
}

TEST(RandomTest, UniformAndNormalMoments) {
  RandomStream r(7);
  const int n = 200000;
  double su = 0, sn = 0, sn2 = 0;
  double lo = 1, hi = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    lo = std::min(lo, u);
    hi = std::max(hi, u);
    su += u;
    const double z = r.normal();
    sn += z;
    sn2 += z * z;
  }
  EXPECT_GE(lo, 0.0);
  EXPECT_LT(hi, 1.0);
  EXPECT_NEAR(su / n, 0.5, 0.003);
  EXPECT_NEAR(sn / n, 0.0, 0.01);
  EXPECT_NEAR(std::sqrt(sn2 / n), 1.0, 0.01);
}

TEST(RandomTest, BelowIsUnbiasedAndInRange) {
  RandomStream r(11);
  std::vector<int> counts(7, 0);
  for (int i = 0; i < 70000; ++i) {
    const uint64_t k = r.below(7);
    ASSERT_LT(k, 7u);
    ++counts[k];
  }
  for (int c : counts) EXPECT_NEAR(c, 10000, 400);
  EXPECT_THROW(r.below(0), std::invalid_argument);
}

TEST(RandomTest, TruncatedNormalAndCategorical) {
  RandomStream r(3);
  for (int i = 0; i < 1000; ++i) {
    const double x = r.truncated_normal(1.72, 0.09, 1.55, 1.90);
    EXPECT_GE(x, 1.55);
    EXPECT_LE(x, 1.90);
  }
  std::vector<int> counts(3, 0);
  for (int i = 0; i < 30000; ++i) ++counts[r.categorical({1.0, 0.0, 2.0})];
  EXPECT_EQ(counts[1], 0);
  EXPECT_NEAR(counts[2] / 30000.0, 2.0 / 3.0, 0.01);
  EXPECT_THROW(r.categorical({0.0, 0.0}), std::invalid_argument);
}

TEST(RandomTest, DerivedSeedsAreDistinct) {
  std::set<uint64_t> seeds;
  for (uint64_t a = 0; a < 4; ++a)
    for (uint64_t b = 0; b < 100; ++b) seeds.insert(derive_stream_seed(20190901, a, b));
  EXPECT_EQ(seeds.size(), 400u);
  EXPECT_NE(derive_stream_seed(1, 2, 3), derive_stream_seed(1, 3, 2));
  EXPECT_EQ(derive_stream_seed(1, 2, 3), derive_stream_seed(1, 2, 3));
}

TEST(RandomTest, DataLayerSeedsAndShuffleAreFixedPerSeed) {
  // derive_seed(seed, stream) is splitmix64 of seed + stream * golden ratio.
  EXPECT_EQ(derive_seed(5, 0), splitmix64(5));
  EXPECT_NE(derive_seed(5, 1), derive_seed(5, 2));
  std::vector<int> a(20), b(20);
  for (int i = 0; i < 20; ++i) a[static_cast<std::size_t>(i)] = b[static_cast<std::size_t>(i)] = i;
  Rng ra(9), rb(9);
  portable_shuffle(a, ra);
  portable_shuffle(b, rb);
  EXPECT_EQ(a, b);
  std::vector<int> sorted = a;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < 20; ++i) EXPECT_EQ(sorted[static_cast<std::size_t>(i)], i);
}

TEST(RandomTest, StreamAndFreeFunctionsDrawTheSameNormals) {
  RandomStream s(77);
  Rng r(77);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(s.normal(), standard_normal(r));
}

}  // namespace
}  // namespace motion
