#include "core/random/random.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace motion {

uint64_t uniform_index(Rng& rng, uint64_t n) {
  if (n == 0) throw std::invalid_argument("uniform_index: n must be positive");
  const uint64_t limit = ~uint64_t{0} - (~uint64_t{0} % n);  // largest multiple of n, exclusive
  for (;;) {
    const uint64_t x = rng();
    if (x < limit) return x % n;
  }
}

double standard_normal(Rng& rng) {
  const double u1 = 1.0 - uniform01(rng);  // (0, 1]
  const double u2 = uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

uint64_t splitmix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

uint64_t derive_seed(uint64_t seed, uint64_t stream) { return splitmix64(seed + stream * 0x9E3779B97F4A7C15ull); }

uint64_t derive_stream_seed(uint64_t seed, uint64_t a, uint64_t b, uint64_t c) {
  uint64_t z = splitmix64(seed);
  z = splitmix64(z ^ (a * 0xD1B54A32D192ED03ull));
  z = splitmix64(z ^ (b * 0xABC98388FB8FAC03ull));
  return splitmix64(z ^ (c * 0x8CB92BA72F3D8DD7ull));
}

double RandomStream::truncated_normal(double mean, double sd, double lo, double hi) {
  for (int i = 0; i < 32; ++i) {
    const double x = normal(mean, sd);
    if (x >= lo && x <= hi) return x;
  }
  return std::clamp(mean, lo, hi);
}

double RandomStream::log_normal_factor(double sd) { return std::exp(sd * normal()); }

std::size_t RandomStream::categorical(const std::vector<double>& weights) {
  double total = 0;
  for (double w : weights) total += std::max(w, 0.0);
  if (!(total > 0)) throw std::invalid_argument("RandomStream::categorical: weights sum to zero");
  const double u = uniform() * total;
  double acc = 0;
  for (std::size_t i = 0; i < weights.size(); ++i) {
    acc += std::max(weights[i], 0.0);
    if (u < acc) return i;
  }
  // Rounding: the last index with positive weight.
  for (std::size_t i = weights.size(); i-- > 0;)
    if (weights[i] > 0) return i;
  return 0;
}

}  // namespace motion
