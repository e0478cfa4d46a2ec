// Layers with named parameters, in the manner of torch.nn.Module.
//
// A module registers its parameters (leaf tensors that require grad),
// buffers (state that is saved but not trained, e.g. batch-norm running
// statistics) and child modules under names; named_parameters() lists them
// with dotted paths such as "branches.0.c1.weight", matching PyTorch's
// state-dict names so checkpoints and golden weights load by name.
#pragma once

#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "core/tensor/tensor.h"

namespace motion {

using Rng = std::mt19937_64;

template <typename T>
using NamedTensors = std::vector<std::pair<std::string, Tensor<T>>>;

template <typename T>
class Module {
 public:
  virtual ~Module() = default;
  Module() = default;
  Module(const Module&) = delete;
  Module& operator=(const Module&) = delete;

  NamedTensors<T> named_parameters() const;
  NamedTensors<T> named_buffers() const;
  // Parameters and buffers: everything a checkpoint stores.
  NamedTensors<T> state() const;
  std::vector<Tensor<T>> parameters() const;
  int64_t parameter_count() const;

  void set_training(bool training);
  bool training() const { return training_; }
  void zero_grad();

 protected:
  Tensor<T> register_parameter(const std::string& name, Tensor<T> value);
  Tensor<T> register_buffer(const std::string& name, Tensor<T> value);
  template <typename M>
  std::shared_ptr<M> register_module(const std::string& name, std::shared_ptr<M> module) {
    children_.emplace_back(name, module);
    return module;
  }

 private:
  void collect(const std::string& prefix, bool parameters, NamedTensors<T>& out) const;

  bool training_ = true;
  NamedTensors<T> parameters_;
  NamedTensors<T> buffers_;
  std::vector<std::pair<std::string, std::shared_ptr<Module<T>>>> children_;
};

extern template class Module<float>;
extern template class Module<double>;

}  // namespace motion
