// Portable random draws for the data layer (augmentation, splits).
//
// std::uniform_real_distribution, std::uniform_int_distribution and
// std::shuffle are implementation-defined, so the same seed can give different
// augmentations or splits with another standard library. These helpers use only
// the raw 64-bit output of std::mt19937_64, whose sequence the standard fixes,
// so a seed means the same thing on every platform:
//   uniform01     (x >> 11) * 2^-53, in [0, 1)
//   uniform_index rejection sampling, unbiased, in [0, n)
//   shuffle       Fisher-Yates from the back with uniform_index
//   derive_seed   SplitMix64 mixing of (seed, stream), to give every trial or
//                 task its own independent generator
#pragma once

#include <cstdint>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

namespace motion {

using Rng = std::mt19937_64;

inline double uniform01(Rng& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// Uniform in [lo, hi) (lo when lo == hi).
inline double uniform_real(Rng& rng, double lo, double hi) { return lo + (hi - lo) * uniform01(rng); }

// Uniform in [0, n), n > 0, without modulo bias.
inline uint64_t uniform_index(Rng& rng, uint64_t n) {
  if (n == 0) throw std::invalid_argument("uniform_index: n must be positive");
  const uint64_t limit = ~uint64_t{0} - (~uint64_t{0} % n);  // largest multiple of n, exclusive
  for (;;) {
    const uint64_t x = rng();
    if (x < limit) return x % n;
  }
}

template <typename T>
void portable_shuffle(std::vector<T>& v, Rng& rng) {
  for (std::size_t i = v.size(); i > 1; --i) {
    const auto j = static_cast<std::size_t>(uniform_index(rng, i));
    std::swap(v[i - 1], v[j]);
  }
}

// SplitMix64 finaliser of seed + stream * golden ratio: independent seeds for
// sub-streams (trial i of a batch, task k) from one user seed.
inline uint64_t derive_seed(uint64_t seed, uint64_t stream) {
  uint64_t z = seed + (stream + 1) * 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace motion
