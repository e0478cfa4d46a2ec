// Index arithmetic shared by the broadcasting ops (internal).
#pragma once

#include <cstdint>
#include <vector>

#include "core/tensor/tensor.h"

namespace motion {

// Strides of `shape` left-padded to `rank`, with 0 for broadcast (size 1)
// dimensions.
inline std::vector<int64_t> broadcast_strides(const Shape& shape, std::size_t rank) {
  std::vector<int64_t> strides(rank, 0);
  int64_t stride = 1;
  for (std::size_t i = 0; i < shape.size(); ++i) {
    const std::size_t src = shape.size() - 1 - i;
    const std::size_t dst = rank - 1 - i;
    strides[dst] = shape[src] == 1 ? 0 : stride;
    stride *= shape[src];
  }
  return strides;
}

// Whether `part` is a per-channel vector of the (B, C, T) shape `full`: a bias {1, C, 1}.
inline bool is_channel_vector(const Shape& full, const Shape& part) {
  return full.size() == 3 && part.size() == 3 && part[0] == 1 && part[1] == full[1] && part[2] == 1 &&
         (full[0] > 1 || full[2] > 1);
}

// Calls f(full_index, part_index) for every element of `full`, where
// part_index is the element of the broadcastable `part` shape it maps to.
template <typename F>
void for_each_broadcast(const Shape& full, const Shape& part, F&& f) {
  const std::size_t rank = full.size();
  const int64_t total = shape_numel(full);
  if (total == 0) return;
  if (rank == 0) {
    f(0, 0);
    return;
  }
  const std::vector<int64_t> strides = broadcast_strides(part, rank);
  const int64_t inner = full[rank - 1];
  const int64_t inner_stride = strides[rank - 1];
  std::vector<int64_t> counter(rank, 0);
  int64_t part_base = 0;
  for (int64_t outer = 0; outer < total; outer += inner) {
    for (int64_t i = 0; i < inner; ++i) f(outer + i, part_base + i * inner_stride);
    // advance the counter over all but the last dimension
    for (std::size_t d = rank - 1; d-- > 0;) {
      part_base += strides[d];
      if (++counter[d] < full[d]) break;
      part_base -= strides[d] * full[d];
      counter[d] = 0;
    }
  }
}

}  // namespace motion
