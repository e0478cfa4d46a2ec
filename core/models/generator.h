// The study's motion generator (chapter 6.1, spec/architectures.md).
//
//   [z (100) ++ y (c)] -> dense 1536 + LeakyReLU(0.2) -> reshape (384, 4)
//   -> up x2, conv 192 k5 p2 + LeakyReLU -> up x2, conv 96 k5 p2 + LeakyReLU
//   -> up x2, conv 48 k5 p2 (linear) -> transpose to (B, 32, 48)
// Output in normalised units. Names: fc, c1, c2, c3 (and bn1, bn2 with batch
// norm, the study's ablation). 639,312 parameters with c = 0, 646,992 with c = 5.
// With rigid_output (beyond the reference network; spec/architectures.md
// "Beyond the reference networks"): c3 has 42 output channels and the
// transposed result goes through a RigidMarkerOutput ("rigid"), 643,812
// parameters with c = 5.
#pragma once

#include <memory>

#include "core/models/rigid_marker_output.h"
#include "core/nn/layers.h"

namespace motion {

struct GeneratorConfig {
  int64_t z_dim = 100;
  int64_t cond_dim = 0;
  bool batch_norm = false;  // batch norm after c1 and c2 (ablation)
  // c3 makes the 42 parameters of a RigidMarkerOutput (rigid_marker_output.h)
  // in place of the 48 marker columns; the output is (B, 32, 48) either way.
  bool rigid_output = false;
  bool grounded_toes = false;       // with rigid_output: the toes kept above the floor (rigid_marker_output.h)
  bool hands_within_reach = false;  // with rigid_output: the hands kept within reach (rigid_marker_output.h)
  bool legs_within_reach = false;   // with rigid_output: the toes kept within their legs' reach
};

template <typename T>
class Generator : public Module<T> {
 public:
  Generator(GeneratorConfig config, Rng& rng);
  // z (B, z_dim), y (B, cond_dim) or undefined when cond_dim == 0 -> (B, 32, 48)
  Tensor<T> forward(const Tensor<T>& z, const Tensor<T>& y);
  const GeneratorConfig& config() const { return config_; }

  std::shared_ptr<Linear<T>> fc;
  std::shared_ptr<Conv1d<T>> c1, c2, c3;
  std::shared_ptr<BatchNorm1d<T>> bn1, bn2;
  std::shared_ptr<RigidMarkerOutput<T>> rigid;  // with rigid_output

 private:
  GeneratorConfig config_;
};

}  // namespace motion
