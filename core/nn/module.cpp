#include "core/nn/module.h"

#include <stdexcept>

namespace motion {

template <typename T>
Tensor<T> Module<T>::register_parameter(const std::string& name, Tensor<T> value) {
  value.set_requires_grad(true);
  parameters_.emplace_back(name, value);
  return value;
}

template <typename T>
Tensor<T> Module<T>::register_buffer(const std::string& name, Tensor<T> value) {
  buffers_.emplace_back(name, value);
  return value;
}

template <typename T>
void Module<T>::collect(const std::string& prefix, bool parameters, NamedTensors<T>& out) const {
  for (const auto& [name, tensor] : parameters ? parameters_ : buffers_) out.emplace_back(prefix + name, tensor);
  for (const auto& [name, child] : children_) child->collect(prefix + name + ".", parameters, out);
}

template <typename T>
NamedTensors<T> Module<T>::named_parameters() const {
  NamedTensors<T> out;
  collect("", true, out);
  return out;
}

template <typename T>
NamedTensors<T> Module<T>::named_buffers() const {
  NamedTensors<T> out;
  collect("", false, out);
  return out;
}

template <typename T>
NamedTensors<T> Module<T>::state() const {
  NamedTensors<T> out = named_parameters();
  for (auto& entry : named_buffers()) out.push_back(std::move(entry));
  return out;
}

template <typename T>
std::vector<Tensor<T>> Module<T>::parameters() const {
  std::vector<Tensor<T>> out;
  for (auto& [name, tensor] : named_parameters()) out.push_back(tensor);
  return out;
}

template <typename T>
int64_t Module<T>::parameter_count() const {
  int64_t n = 0;
  for (const auto& [name, tensor] : named_parameters()) n += tensor.numel();
  return n;
}

template <typename T>
void Module<T>::set_training(bool training) {
  training_ = training;
  for (auto& [name, child] : children_) child->set_training(training);
}

template <typename T>
void Module<T>::zero_grad() {
  for (auto& [name, tensor] : named_parameters()) tensor.zero_grad();
}

template class Module<float>;
template class Module<double>;

}  // namespace motion
