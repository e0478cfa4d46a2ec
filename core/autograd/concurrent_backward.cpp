#include "core/autograd/concurrent_backward.h"

#include <functional>
#include <stdexcept>

#include "core/autograd/engine.h"
#include "core/autograd/grad_mode.h"
#include "core/ops/elementwise.h"
#include "core/parallel/run_concurrently.h"

namespace motion {

template <typename T>
void backward_sum_concurrently(const std::vector<Tensor<T>>& losses, std::vector<Tensor<T>> leaves) {
  for (const auto& leaf : leaves) {
    if (!leaf.is_leaf() || !leaf.requires_grad()) {
      throw std::invalid_argument("backward_sum_concurrently: every target must be a leaf that requires grad");
    }
  }
  std::vector<std::vector<Tensor<T>>> grads(losses.size());
  std::vector<std::function<void()>> tasks;
  for (std::size_t i = 0; i < losses.size(); ++i) {
    tasks.push_back([&, i] { grads[i] = grad<T>({losses[i]}, leaves); });
  }
  run_concurrently(tasks);
  const GradModeGuard no_graph(false);
  for (std::size_t j = 0; j < leaves.size(); ++j) {
    Tensor<T> sum = leaves[j].grad();
    for (std::size_t i = 0; i < losses.size(); ++i) sum = sum.defined() ? add(sum, grads[i][j]) : grads[i][j].clone();
    leaves[j].set_grad(sum);
  }
}

template void backward_sum_concurrently(const std::vector<TensorF>&, std::vector<TensorF>);
template void backward_sum_concurrently(const std::vector<TensorD>&, std::vector<TensorD>);

}  // namespace motion
