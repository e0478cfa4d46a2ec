// The two loops of nearest upsampling along time (internal to the ops):
// upsample_nearest1d and its adjoint, and conv1d over an upsampled input.
#pragma once

#include <algorithm>
#include <cstdint>

namespace motion {

// dst[i * factor + f] = src[i] for i < count and f < factor.
template <typename T>
void repeat_steps_into(const T* src, int64_t count, int64_t factor, T* dst) {
  if (factor == 1) {
    std::copy_n(src, count, dst);
  } else if (factor == 2) {  // the generator's: a constant factor the compiler vectorises
    for (int64_t i = 0; i < count; ++i) dst[2 * i] = dst[2 * i + 1] = src[i];
  } else {
    for (int64_t i = 0; i < count; ++i) std::fill_n(dst + i * factor, factor, src[i]);
  }
}

// dst[i] = src[i * factor] + src[i * factor + 1] + ... in that order, for i < count.
template <typename T>
void sum_steps_into(const T* src, int64_t count, int64_t factor, T* dst) {
  for (int64_t i = 0; i < count; ++i) {
    T sum = src[i * factor];
    for (int64_t f = 1; f < factor; ++f) sum += src[i * factor + f];
    dst[i] = sum;
  }
}

}  // namespace motion
