// The project's one random module: portable draws for the simulator, the data
// layer (augmentation, splits) and the generator's latent vectors.
//
// The standard fixes the output sequence of std::mt19937_64 but not the
// algorithms of std::uniform_real_distribution, std::normal_distribution,
// std::shuffle and friends, so those would give different corpora, splits and
// motions with another standard library. Everything here uses only the
// engine's raw 64-bit outputs, so a seed means the same thing everywhere:
//   uniform01          (x >> 11) * 2^-53, in [0, 1)
//   uniform_index      rejection sampling, unbiased, in [0, n)
//   portable_shuffle   Fisher-Yates from the back with uniform_index
//   standard_normal    Box-Muller with two uniforms per draw (no cached second value)
// Sub-streams (every participant, trial, task or motion its own independent
// generator) come from SplitMix64 mixing of a seed with stream indices:
//   derive_seed(seed, stream)              one index (data layer, generator)
//   derive_stream_seed(seed, a, b, c)      up to three indices (simulator)
// so drawing item k never depends on how many draws item k-1 made, and a
// corpus or batch can be made in any order or in parallel with identical
// results.
#pragma once

#include <cstdint>
#include <random>
#include <utility>
#include <vector>

namespace motion {

using Rng = std::mt19937_64;

inline double uniform01(Rng& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// Uniform in [lo, hi) (lo when lo == hi).
inline double uniform_real(Rng& rng, double lo, double hi) { return lo + (hi - lo) * uniform01(rng); }

// Uniform in [0, n), n > 0, without modulo bias; throws std::invalid_argument for n == 0.
uint64_t uniform_index(Rng& rng, uint64_t n);

// Standard normal by Box-Muller: sqrt(-2 ln u1) cos(2 pi u2), u1 in (0, 1], u2 in [0, 1).
double standard_normal(Rng& rng);

template <typename T>
void portable_shuffle(std::vector<T>& v, Rng& rng) {
  for (std::size_t i = v.size(); i > 1; --i) {
    const auto j = static_cast<std::size_t>(uniform_index(rng, i));
    std::swap(v[i - 1], v[j]);
  }
}

// SplitMix64: the finaliser of x + the golden ratio.
uint64_t splitmix64(uint64_t x);

// splitmix64(seed + stream * golden ratio): independent seeds for sub-streams
// (trial i of a batch, task k) from one user seed.
uint64_t derive_seed(uint64_t seed, uint64_t stream);

// An independent seed for sub-stream (a, b, c) of `seed`, each index mixed in
// by its own SplitMix64 round.
uint64_t derive_stream_seed(uint64_t seed, uint64_t a, uint64_t b = 0, uint64_t c = 0);

// A generator with the draws the simulator needs, all from raw engine outputs.
class RandomStream {
 public:
  explicit RandomStream(uint64_t seed) : engine_(seed) {}

  uint64_t next() { return engine_(); }
  double uniform() { return uniform01(engine_); }  // [0, 1)
  double uniform(double lo, double hi) { return uniform_real(engine_, lo, hi); }
  // Unbiased integer in [0, n), n > 0.
  uint64_t below(uint64_t n) { return uniform_index(engine_, n); }
  bool bernoulli(double p) { return uniform() < p; }
  double normal() { return standard_normal(engine_); }
  double normal(double mean, double sd) { return mean + sd * normal(); }
  // Normal(mean, sd) redrawn until inside [lo, hi] (at most 32 times, then the mean clamped).
  double truncated_normal(double mean, double sd, double lo, double hi);
  // exp(Normal(0, sd)): a multiplicative factor with median 1.
  double log_normal_factor(double sd);
  // Index drawn with probability proportional to weights[i] (>= 0, sum > 0).
  std::size_t categorical(const std::vector<double>& weights);

  Rng& engine() { return engine_; }

 private:
  Rng engine_;
};

}  // namespace motion
