// backward() of a sum of losses whose graphs share only leaves (the critic's
// loss terms on real, fake and interpolated motions share its weights): each
// loss's graph is differentiated as its own task on the engine's threads.
#pragma once

#include <vector>

#include "core/tensor/tensor.h"

namespace motion {

// Adds d(losses[0] + losses[1] + ...) / d leaf to leaf.grad() for each of
// `leaves` (each must require grad). Each loss (one element each) is
// differentiated with respect to the leaves in its own task
// (run_concurrently), then the gradients are summed in the order of the
// losses, so the result depends only on the thread count. Graphs that share
// more than leaves are still differentiated correctly, the shared part once
// per loss.
template <typename T>
void backward_sum_concurrently(const std::vector<Tensor<T>>& losses, std::vector<Tensor<T>> leaves);

}  // namespace motion
