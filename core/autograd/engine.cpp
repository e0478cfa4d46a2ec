#include "core/autograd/engine.h"

#include <stdexcept>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "core/autograd/grad_mode.h"
#include "core/autograd/node.h"
#include "core/ops/elementwise.h"

namespace motion {
namespace {

template <typename T>
using Key = const TensorImpl<T>*;

// Tensors reachable from `outputs` through grad_fn edges, in an order where
// every tensor comes before the inputs of its node (reverse post-order).
template <typename T>
std::vector<Tensor<T>> topological_order(const std::vector<Tensor<T>>& outputs) {
  std::vector<Tensor<T>> post_order;
  std::unordered_set<Key<T>> visited;
  std::vector<std::pair<Tensor<T>, std::size_t>> stack;  // tensor, next input to visit
  for (const auto& out : outputs) {
    if (!out.defined() || !visited.insert(out.impl()).second) continue;
    stack.emplace_back(out, 0);
    while (!stack.empty()) {
      auto& [tensor, next] = stack.back();
      const auto& node = tensor.grad_fn();
      if (node && next < node->inputs().size()) {
        const Tensor<T>& input = node->inputs()[next++];
        if (input.defined() && input.requires_grad() && visited.insert(input.impl()).second) {
          stack.emplace_back(input, 0);
        }
        continue;
      }
      post_order.push_back(tensor);
      stack.pop_back();
    }
  }
  return {post_order.rbegin(), post_order.rend()};
}

// Runs the backward pass. `is_target(t)` says whether t's gradient is wanted.
template <typename T, typename IsTarget>
std::unordered_map<Key<T>, Tensor<T>> run_backward(const std::vector<Tensor<T>>& outputs,
                                                   const std::vector<Tensor<T>>& grad_outputs, IsTarget is_target) {
  const std::vector<Tensor<T>> order = topological_order(outputs);

  // A tensor is needed when it is a target or leads to one.
  std::unordered_set<Key<T>> needed;
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    const Tensor<T>& t = *it;
    bool need = is_target(t);
    if (!need && t.grad_fn()) {
      for (const auto& input : t.grad_fn()->inputs()) {
        if (input.defined() && needed.count(input.impl())) {
          need = true;
          break;
        }
      }
    }
    if (need) needed.insert(t.impl());
  }

  if (!grad_outputs.empty() && grad_outputs.size() != outputs.size()) {
    throw std::invalid_argument(std::to_string(grad_outputs.size()) + " grad_outputs for " +
                                std::to_string(outputs.size()) + " outputs");
  }
  std::unordered_map<Key<T>, Tensor<T>> grads;
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const Tensor<T>& out = outputs[i];
    Tensor<T> g;
    if (i < grad_outputs.size() && grad_outputs[i].defined()) {
      g = grad_outputs[i];
      if (g.shape() != out.shape()) {
        throw std::invalid_argument("grad_output of shape " + shape_to_string(g.shape()) + " for an output of shape " +
                                    shape_to_string(out.shape()));
      }
    } else {
      if (out.numel() != 1) {
        throw std::invalid_argument("grad of an output of shape " + shape_to_string(out.shape()) +
                                    " needs an explicit grad_output");
      }
      g = Tensor<T>::ones(out.shape());
    }
    auto [it, inserted] = grads.emplace(out.impl(), g);
    if (!inserted) it->second = add(it->second, g);
  }

  for (const Tensor<T>& t : order) {
    const auto& node = t.grad_fn();
    if (!node || !needed.count(t.impl())) continue;
    auto found = grads.find(t.impl());
    if (found == grads.end()) continue;
    const Tensor<T> g = found->second;
    if (!is_target(t)) grads.erase(found);  // free intermediate gradients early

    const auto& inputs = node->inputs();
    std::vector<bool> needs(inputs.size());
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      needs[i] = inputs[i].defined() && inputs[i].requires_grad() && needed.count(inputs[i].impl()) > 0;
    }
    std::vector<Tensor<T>> input_grads = node->backward(g, needs);
    if (input_grads.size() != inputs.size()) {
      throw std::logic_error("backward of " + node->name() + " returned the wrong number of gradients");
    }
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      if (!needs[i] || !input_grads[i].defined()) continue;
      if (input_grads[i].shape() != inputs[i].shape()) {
        throw std::logic_error("backward of " + node->name() + " returned a gradient of shape " +
                               shape_to_string(input_grads[i].shape()) + " for an input of shape " +
                               shape_to_string(inputs[i].shape()));
      }
      auto [it, inserted] = grads.emplace(inputs[i].impl(), input_grads[i]);
      if (!inserted) it->second = add(it->second, input_grads[i]);
    }
  }
  return grads;
}

}  // namespace

template <typename T>
std::vector<Tensor<T>> grad(const std::vector<Tensor<T>>& outputs, const std::vector<Tensor<T>>& inputs,
                            const std::vector<Tensor<T>>& grad_outputs, bool create_graph) {
  GradModeGuard mode(create_graph);
  std::unordered_set<Key<T>> targets;
  for (const auto& input : inputs) targets.insert(input.impl());
  auto grads = run_backward(outputs, grad_outputs, [&](const Tensor<T>& t) { return targets.count(t.impl()) > 0; });
  std::vector<Tensor<T>> result;
  result.reserve(inputs.size());
  for (const auto& input : inputs) {
    auto it = grads.find(input.impl());
    result.push_back(it != grads.end() ? it->second : Tensor<T>::zeros(input.shape()));
  }
  return result;
}

namespace {

// leaf.grad += grads[leaf] for each leaf that has a gradient.
template <typename T>
void accumulate_into(std::vector<Tensor<T>>& leaves, const std::unordered_map<Key<T>, Tensor<T>>& grads) {
  for (auto& leaf : leaves) {
    auto it = grads.find(leaf.impl());
    if (it == grads.end()) continue;
    Tensor<T> g = it->second.detach();
    Tensor<T> existing = leaf.grad();
    leaf.set_grad(existing.defined() ? add(existing, g) : g.clone());
  }
}

}  // namespace

template <typename T>
void backward(const Tensor<T>& loss, const Tensor<T>& grad_output) {
  GradModeGuard mode(false);
  std::vector<Tensor<T>> leaves;
  auto grads = run_backward<T>({loss}, {grad_output}, [&](const Tensor<T>& t) {
    const bool leaf = t.is_leaf() && t.requires_grad();
    if (leaf) leaves.push_back(t);
    return leaf;
  });
  accumulate_into(leaves, grads);
}

template <typename T>
void backward_into(const Tensor<T>& loss, std::vector<Tensor<T>> leaves) {
  GradModeGuard mode(false);
  std::unordered_set<Key<T>> targets;
  for (const auto& leaf : leaves) {
    if (!leaf.is_leaf() || !leaf.requires_grad()) {
      throw std::invalid_argument("backward_into: every target must be a leaf that requires grad");
    }
    targets.insert(leaf.impl());
  }
  auto grads = run_backward<T>({loss}, {Tensor<T>()}, [&](const Tensor<T>& t) { return targets.count(t.impl()) > 0; });
  accumulate_into(leaves, grads);
}

template std::vector<TensorF> grad(const std::vector<TensorF>&, const std::vector<TensorF>&,
                                   const std::vector<TensorF>&, bool);
template std::vector<TensorD> grad(const std::vector<TensorD>&, const std::vector<TensorD>&,
                                   const std::vector<TensorD>&, bool);
template void backward(const TensorF&, const TensorF&);
template void backward(const TensorD&, const TensorD&);
template void backward_into(const TensorF&, std::vector<TensorF>);
template void backward_into(const TensorD&, std::vector<TensorD>);

}  // namespace motion
