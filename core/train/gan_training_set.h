// The samples a conditional GAN trains on (gan_trainer.h): each with its
// condition vector and condition cell.
#pragma once

#include <cstdint>
#include <vector>

#include "core/tensor/tensor.h"

namespace motion {

// The training samples, in the networks' units.
struct GanTrainingSet {
  TensorF x;                   // (N, frames, features)
  TensorF y;                   // (N, c), undefined for an unconditional GAN
  std::vector<int64_t> cells;  // condition cell of each sample
  int64_t size() const { return static_cast<int64_t>(cells.size()); }
};

}  // namespace motion
