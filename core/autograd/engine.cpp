#include "core/autograd/engine.h"

#include <algorithm>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "core/autograd/grad_mode.h"
#include "core/autograd/node.h"
#include "core/ops/elementwise.h"
#include "core/parallel/run_concurrently.h"
#include "core/parallel/thread_pool.h"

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

// One gradient a tensor receives: from the node at position `from` of the
// order (or, with from = -1, the seed of output `slot`), through its input `slot`.
template <typename T>
struct Contribution {
  int64_t from;
  std::size_t slot;
  Tensor<T> grad;
};

// The tensors of one backward pass in topological order, which of them lead
// to a target, where each node passes its gradients (the position of its
// input i, or -1 for an input that leads to no target), and for each tensor
// how many of its consumers have yet to pass their gradient on (it is ready
// when none are left).
template <typename T>
struct BackwardPlan {
  std::vector<Tensor<T>> order;
  std::unordered_map<Key<T>, std::size_t> position;
  std::vector<char> target, needed;
  std::vector<std::vector<int64_t>> edges;
  std::vector<int> pending;
  std::vector<std::vector<Contribution<T>>> received;

  bool leads_to_target(const Tensor<T>& t) const {
    if (!t.defined() || !t.requires_grad()) return false;
    const auto it = position.find(t.impl());
    return it != position.end() && needed[it->second];
  }
  // needs[i]: whether the node of the tensor at `pos` passes a gradient to its input i.
  std::vector<bool> needs(std::size_t pos) const {
    std::vector<bool> out;
    for (const int64_t to : edges[pos]) out.push_back(to >= 0);
    return out;
  }
};

template <typename T, typename IsTarget>
BackwardPlan<T> plan_backward(const std::vector<Tensor<T>>& outputs, IsTarget is_target) {
  BackwardPlan<T> plan;
  plan.order = topological_order(outputs);
  const std::size_t n = plan.order.size();
  for (std::size_t i = 0; i < n; ++i) plan.position.emplace(plan.order[i].impl(), i);
  plan.target.assign(n, 0);
  plan.needed.assign(n, 0);
  for (std::size_t i = n; i-- > 0;) {  // inputs come after their consumers: decide them first
    const Tensor<T>& t = plan.order[i];
    plan.target[i] = is_target(t);  // once per tensor: backward() collects the leaves it is asked about
    bool need = plan.target[i];
    if (!need && t.grad_fn()) {
      for (const auto& input : t.grad_fn()->inputs()) need = need || plan.leads_to_target(input);
    }
    plan.needed[i] = need;
  }
  plan.edges.resize(n);
  plan.pending.assign(n, 0);
  plan.received.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!plan.needed[i] || !plan.order[i].grad_fn()) continue;
    for (const auto& input : plan.order[i].grad_fn()->inputs()) {
      const bool leads = plan.leads_to_target(input);
      const int64_t to = leads ? static_cast<int64_t>(plan.position.at(input.impl())) : -1;
      plan.edges[i].push_back(to);
      if (leads) ++plan.pending[static_cast<std::size_t>(to)];
    }
  }
  return plan;
}

// The seeds: grad_outputs, or 1 for one-element outputs.
template <typename T>
void seed_outputs(BackwardPlan<T>& plan, const std::vector<Tensor<T>>& outputs,
                  const std::vector<Tensor<T>>& grad_outputs) {
  if (!grad_outputs.empty() && grad_outputs.size() != outputs.size()) {
    throw std::invalid_argument(std::to_string(grad_outputs.size()) + " grad_outputs for " +
                                std::to_string(outputs.size()) + " outputs");
  }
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
    if (out.defined()) plan.received[plan.position.at(out.impl())].push_back({-1, i, g});
  }
}

// A tensor's gradient: what it received, summed in the order of the nodes
// that sent it (the seeds first), as a pass over the nodes one by one adds them.
template <typename T>
Tensor<T> summed(std::vector<Contribution<T>>& received) {
  std::sort(received.begin(), received.end(),
            [](const auto& a, const auto& b) { return a.from != b.from ? a.from < b.from : a.slot < b.slot; });
  Tensor<T> sum;
  for (const auto& c : received) sum = sum.defined() ? add(sum, c.grad) : c.grad;
  received.clear();
  return sum;
}

// A node to run: the tensor's position, its gradient and what its inputs get back.
template <typename T>
struct NodeRun {
  std::size_t pos;
  Tensor<T> grad;
  std::vector<bool> needs;
  std::vector<Tensor<T>> input_grads;
  int64_t size;  // the largest tensor it reads or writes, in elements
};

template <typename T>
void run_node(const BackwardPlan<T>& plan, NodeRun<T>& run) {
  const auto& node = plan.order[run.pos].grad_fn();
  run.input_grads = node->backward(run.grad, run.needs);
  const auto& inputs = node->inputs();
  if (run.input_grads.size() != inputs.size()) {
    throw std::logic_error("backward of " + node->name() + " returned the wrong number of gradients");
  }
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    if (run.needs[i] && run.input_grads[i].defined() && run.input_grads[i].shape() != inputs[i].shape()) {
      throw std::logic_error("backward of " + node->name() + " returned a gradient of shape " +
                             shape_to_string(run.input_grads[i].shape()) + " for an input of shape " +
                             shape_to_string(inputs[i].shape()));
    }
  }
}

// Runs one wave of ready nodes. Large nodes (at least kMinElementsPerChunk
// elements) of the same op and size are the same step of independent
// branches (the critic's passes over real and fake motions): each such group
// runs concurrently, each node whole on one thread. Every other node runs
// alone, its ops split over the threads.
template <typename T>
void run_wave(const BackwardPlan<T>& plan, std::vector<NodeRun<T>>& wave) {
  std::map<std::pair<std::string, int64_t>, std::vector<NodeRun<T>*>> groups;
  for (auto& run : wave) {
    if (run.size >= kMinElementsPerChunk) groups[{plan.order[run.pos].grad_fn()->name(), run.size}].push_back(&run);
  }
  for (auto& run : wave) {
    const auto group = groups.find({plan.order[run.pos].grad_fn()->name(), run.size});
    if (group == groups.end() || group->second.size() < 2) run_node(plan, run);
  }
  for (const auto& [key, runs] : groups) {
    if (runs.size() < 2) continue;
    std::vector<std::function<void()>> tasks;
    for (NodeRun<T>* run : runs) tasks.push_back([&plan, run] { run_node(plan, *run); });
    run_concurrently(tasks);
  }
}

// Passes a run node's gradients (none for a node that had no gradient to
// run on) to its inputs and marks its edges done; adds the inputs that
// became ready to `ready`.
template <typename T>
void pass_on(BackwardPlan<T>& plan, const NodeRun<T>* run, std::size_t pos, std::vector<std::size_t>& ready) {
  const std::vector<int64_t>& edges = plan.edges[pos];
  for (std::size_t i = 0; i < edges.size(); ++i) {
    if (edges[i] < 0) continue;
    const auto to = static_cast<std::size_t>(edges[i]);
    if (run != nullptr && run->input_grads[i].defined()) {
      plan.received[to].push_back({static_cast<int64_t>(pos), i, run->input_grads[i]});
    }
    if (--plan.pending[to] == 0) ready.push_back(to);
  }
}

// Runs the backward pass. `is_target(t)` says whether t's gradient is wanted.
// Nodes run in waves of those whose consumers have all passed their
// gradients on; each tensor's gradient is summed in the order of the
// consumers, so the values do not depend on how the waves ran.
template <typename T, typename IsTarget>
std::unordered_map<Key<T>, Tensor<T>> run_backward(const std::vector<Tensor<T>>& outputs,
                                                   const std::vector<Tensor<T>>& grad_outputs, IsTarget is_target) {
  BackwardPlan<T> plan = plan_backward(outputs, is_target);
  seed_outputs(plan, outputs, grad_outputs);
  std::unordered_map<Key<T>, Tensor<T>> grads;
  std::vector<std::size_t> ready;
  for (std::size_t i = 0; i < plan.order.size(); ++i) {
    if (plan.needed[i] && plan.pending[i] == 0) ready.push_back(i);
  }
  while (!ready.empty()) {
    std::sort(ready.begin(), ready.end());
    std::vector<NodeRun<T>> wave;
    std::vector<std::size_t> idle;  // ready tensors with no node to run
    for (const std::size_t pos : ready) {
      const Tensor<T>& t = plan.order[pos];
      Tensor<T> g = summed(plan.received[pos]);
      if (g.defined() && plan.target[pos]) grads.emplace(t.impl(), g);
      if (!t.grad_fn()) continue;
      if (!g.defined()) {
        idle.push_back(pos);
        continue;
      }
      NodeRun<T> run{pos, g, plan.needs(pos), {}, g.numel()};
      for (const auto& input : t.grad_fn()->inputs())
        run.size = std::max(run.size, input.defined() ? input.numel() : 0);
      wave.push_back(std::move(run));
    }
    run_wave(plan, wave);
    ready.clear();
    for (const std::size_t pos : idle) pass_on<T>(plan, nullptr, pos, ready);
    for (const auto& run : wave) pass_on(plan, &run, run.pos, ready);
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
