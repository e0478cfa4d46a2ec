// Portable random draws for the simulator.
//
// The standard fixes the output sequence of std::mt19937_64 but not the
// algorithms of std::uniform_real_distribution, std::normal_distribution and
// friends, so those would give different corpora with different standard
// libraries. RandomStream uses only the engine's raw 64-bit outputs:
//   uniform      (x >> 11) * 2^-53, in [0, 1)
//   below(n)     rejection sampling, unbiased, in [0, n)
//   normal       Box-Muller with two uniforms per draw (no cached second value)
// derive_seed mixes a seed with stream indices (SplitMix64) so that every
// participant, trial and task has its own independent stream: simulating trial
// k never depends on how many draws trial k-1 made, and the corpus can be
// generated in any order or in parallel with identical results.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

namespace motion::sim {

// SplitMix64 finaliser.
uint64_t splitmix64(uint64_t x);
// An independent seed for sub-stream (a, b, c) of `seed`.
uint64_t derive_seed(uint64_t seed, uint64_t a, uint64_t b = 0, uint64_t c = 0);

class RandomStream {
 public:
  explicit RandomStream(uint64_t seed) : engine_(seed) {}

  uint64_t next() { return engine_(); }
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Unbiased integer in [0, n), n > 0.
  uint64_t below(uint64_t n);
  bool bernoulli(double p) { return uniform() < p; }
  double normal();  // standard normal
  double normal(double mean, double sd) { return mean + sd * normal(); }
  // Normal(mean, sd) redrawn until inside [lo, hi] (at most 32 times, then clamped).
  double truncated_normal(double mean, double sd, double lo, double hi);
  // exp(Normal(0, sd)): a multiplicative factor with median 1.
  double log_normal_factor(double sd);
  // Index drawn with probability proportional to weights[i] (>= 0, sum > 0).
  std::size_t categorical(const std::vector<double>& weights);

  std::mt19937_64& engine() { return engine_; }

 private:
  std::mt19937_64 engine_;
};

}  // namespace motion::sim
