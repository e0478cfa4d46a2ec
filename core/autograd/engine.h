// Reverse-mode differentiation over the recorded graph.
#pragma once

#include <vector>

#include "core/tensor/tensor.h"

namespace motion {

// Gradients of sum_i <outputs[i], grad_outputs[i]> with respect to `inputs`
// (PyTorch's torch.autograd.grad). grad_outputs may be empty when every
// output has one element (then it is 1). With create_graph the results are
// themselves differentiable. An input that the outputs do not depend on gets
// a zero tensor of its shape.
template <typename T>
std::vector<Tensor<T>> grad(const std::vector<Tensor<T>>& outputs, const std::vector<Tensor<T>>& inputs,
                            const std::vector<Tensor<T>>& grad_outputs = {}, bool create_graph = false);

// Accumulates d loss / d leaf into leaf.grad() for every leaf that requires
// grad (PyTorch's loss.backward()). `loss` must have one element unless
// grad_output is given.
template <typename T>
void backward(const Tensor<T>& loss, const Tensor<T>& grad_output = Tensor<T>());

// backward(loss) into these leaves only (each must require grad): parts of
// the graph that lead to none of them are not differentiated, say the
// critic's weights in a generator step. The leaves get the same gradients
// backward(loss) would give them.
template <typename T>
void backward_into(const Tensor<T>& loss, std::vector<Tensor<T>> leaves);

}  // namespace motion
