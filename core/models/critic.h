// The study's critic (chapter 6.2, spec/architectures.md), no batch norm.
//
//   x (B, 32, 48) -> (B, 48, 32) ++ y broadcast over time (c channels)
//   -> conv 96 k5 s2 p2 + LeakyReLU(0.2) -> conv 192 k5 s2 p2 + LeakyReLU
//   -> conv 384 k5 s2 p2 + LeakyReLU -> flatten (1536) -> dense 1 (linear)
// Names: c1, c2, c3, fc (bn2, bn3 with batch norm, the DCGAN ablation).
#pragma once

#include <memory>

#include "core/nn/layers.h"

namespace motion {

struct CriticConfig {
  int64_t cond_dim = 0;
  int64_t frames = 32;
  int64_t features = 48;
  bool batch_norm = false;  // batch norm after c2 and c3 (DCGAN discriminator)
  int64_t outputs = 1;      // width of fc: 1 for a critic's score, K for K-class logits (an auxiliary classifier)
};

template <typename T>
class Critic : public Module<T> {
 public:
  Critic(CriticConfig config, Rng& rng);
  // x (B, frames, features), y (B, cond_dim) or undefined -> score (B, outputs)
  Tensor<T> forward(const Tensor<T>& x, const Tensor<T>& y);
  const CriticConfig& config() const { return config_; }

  std::shared_ptr<Conv1d<T>> c1, c2, c3;
  std::shared_ptr<Linear<T>> fc;
  std::shared_ptr<BatchNorm1d<T>> bn2, bn3;

 private:
  CriticConfig config_;
};

// WGAN-GP penalty (Gulrajani et al. 2017), without lambda:
//   x_hat = eps * real + (1 - eps) * fake,  eps (B, 1, 1)
//   GP = mean_i (||d sum(D(x_hat)) / d x_hat_i||_2 - 1)^2
// The result is differentiable with respect to the critic's parameters
// (the gradient is taken with create_graph).
template <typename T>
Tensor<T> gradient_penalty(Critic<T>& critic, const Tensor<T>& real, const Tensor<T>& fake, const Tensor<T>& y,
                           const Tensor<T>& eps);

}  // namespace motion
