// A node of the autograd graph: the op that produced one tensor.
//
// backward() maps the gradient of the output to the gradients of the inputs
// and is written only with differentiable ops. When the engine runs it with
// grad mode on (create_graph), the gradients it returns carry their own graph
// and can be differentiated again (double backward).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/autograd/grad_mode.h"
#include "core/tensor/tensor.h"

namespace motion {

template <typename T>
class Node {
 public:
  using Tensors = std::vector<Tensor<T>>;
  // grad_output has the output's shape. needs[i] says whether input i's
  // gradient is wanted; the result has one entry per input, undefined where
  // not wanted or where the input does not influence the output.
  using BackwardFn = std::function<Tensors(const Tensor<T>& grad_output, const std::vector<bool>& needs)>;

  Node(std::string name, Tensors inputs, BackwardFn backward)
      : name_(std::move(name)), inputs_(std::move(inputs)), backward_(std::move(backward)) {}

  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  // Tears the graph down iteratively: releasing a long chain (y = f(f(...f(x))))
  // recursively, node -> input tensor -> its node -> ..., would overflow the
  // stack. Nodes that only this chain owns are detached into a worklist and
  // destroyed one by one with their inputs already taken away.
  ~Node() {
    backward_ = nullptr;  // captured tensors first; shared ones are still held by inputs_
    std::vector<std::shared_ptr<Node>> pending;
    take_private_inputs(pending);
    while (!pending.empty()) {
      std::shared_ptr<Node> node = std::move(pending.back());
      pending.pop_back();
      node->backward_ = nullptr;
      node->take_private_inputs(pending);
    }  // each node dies here with no inputs left to recurse into
  }

  const std::string& name() const { return name_; }
  const Tensors& inputs() const { return inputs_; }
  Tensors backward(const Tensor<T>& grad_output, const std::vector<bool>& needs) const {
    return backward_(grad_output, needs);
  }

 private:
  void take_private_inputs(std::vector<std::shared_ptr<Node>>& pending) {
    for (Tensor<T>& t : inputs_) {
      if (!t.defined() || t.use_count() != 1 || !t.grad_fn() || t.grad_fn().use_count() != 1) continue;
      pending.push_back(t.grad_fn());
      t.set_grad_fn(nullptr);
    }
    inputs_.clear();
  }

  std::string name_;
  Tensors inputs_;
  BackwardFn backward_;
};

// True when an op on these inputs must record a node.
template <typename T>
bool should_record(const std::vector<Tensor<T>>& inputs) {
  if (!GradMode::enabled()) return false;
  for (const auto& t : inputs) {
    if (t.defined() && t.requires_grad()) return true;
  }
  return false;
}

// Attaches a node to an op's freshly computed output when grad mode is on and
// an input requires grad. The backward function must not capture `output`
// (that would make a reference cycle); it may capture inputs and constants.
template <typename T>
Tensor<T> record(Tensor<T> output, const char* name, std::vector<Tensor<T>> inputs,
                 typename Node<T>::BackwardFn backward) {
  if (should_record(inputs)) {
    output.set_grad_fn(std::make_shared<Node<T>>(name, std::move(inputs), std::move(backward)));
  }
  return output;
}

}  // namespace motion
