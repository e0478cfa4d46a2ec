// The critic's passes of one training step (D on real, fake and mismatched
// motions, and the gradient penalty) run concurrently over the engine's
// threads. They share only the critic's weights, which a pass reads and never
// writes, so each pass is one task (core/parallel/run_concurrently.h).
#pragma once

#include <vector>

#include "core/models/critic.h"

namespace motion {

// What the penalty is taken at (see gradient_penalty); no penalty when eps is undefined.
template <typename T>
struct PenaltyInputs {
  Tensor<T> real, fake, y, eps;
};

template <typename T>
struct CriticPassInput {
  Tensor<T> x, y;
};

template <typename T>
struct CriticPassResults {
  std::vector<Tensor<T>> scores;  // critic.forward(x, y) for each input, in order
  Tensor<T> penalty;              // gradient_penalty(...), undefined without eps
};

// The scores and the penalty, each with its graph, the same values as calling
// critic.forward and gradient_penalty one after another on one thread. A
// critic with batch norm (whose running statistics each training-mode pass
// updates) runs them in that order on the caller instead.
template <typename T>
CriticPassResults<T> run_critic_passes(Critic<T>& critic, const std::vector<CriticPassInput<T>>& inputs,
                                       const PenaltyInputs<T>& penalty);

}  // namespace motion
