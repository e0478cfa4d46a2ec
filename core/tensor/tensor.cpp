#include "core/tensor/tensor.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "core/autograd/node.h"
#include "core/tensor/storage.h"

namespace motion {

int64_t shape_numel(const Shape& shape) {
  for (int64_t d : shape) {
    if (d < 0) throw std::invalid_argument("negative dimension in shape " + shape_to_string(shape));
    if (d == 0) return 0;  // before multiplying: [2^40, 2^40, 0] is empty, not an overflow
  }
  int64_t n = 1;
  for (int64_t d : shape) {
    if (__builtin_mul_overflow(n, d, &n)) {
      throw std::invalid_argument("shape " + shape_to_string(shape) + " has more than 2^63 elements");
    }
  }
  return n;
}

std::string shape_to_string(const Shape& shape) {
  std::ostringstream out;
  out << "(";
  for (std::size_t i = 0; i < shape.size(); ++i) out << (i ? ", " : "") << shape[i];
  out << ")";
  return out.str();
}

template <typename T>
Tensor<T> Tensor<T>::empty(const Shape& shape) {
  auto impl = std::make_shared<TensorImpl<T>>();
  impl->shape = shape;
  impl->numel = shape_numel(shape);
  impl->storage = allocate_storage<T>(impl->numel);
  return Tensor(std::move(impl));
}

template <typename T>
Tensor<T> Tensor<T>::zeros(const Shape& shape) {
  return full(shape, T(0));
}

template <typename T>
Tensor<T> Tensor<T>::ones(const Shape& shape) {
  return full(shape, T(1));
}

template <typename T>
Tensor<T> Tensor<T>::full(const Shape& shape, T value) {
  Tensor t = empty(shape);
  std::fill_n(t.data(), t.numel(), value);
  return t;
}

template <typename T>
Tensor<T> Tensor<T>::scalar(T value) {
  return full(Shape{}, value);
}

template <typename T>
Tensor<T> Tensor<T>::from_vector(const Shape& shape, std::vector<T> values) {
  if (static_cast<int64_t>(values.size()) != shape_numel(shape)) {
    throw std::invalid_argument("from_vector: " + std::to_string(values.size()) + " values for shape " +
                                shape_to_string(shape));
  }
  Tensor t = empty(shape);
  std::copy(values.begin(), values.end(), t.data());
  return t;
}

namespace {
template <typename Impl>
Impl& checked(const std::shared_ptr<Impl>& impl) {
  if (!impl) throw std::logic_error("operation on an undefined tensor");
  return *impl;
}
}  // namespace

template <typename T>
const Shape& Tensor<T>::shape() const {
  return checked(impl_).shape;
}

template <typename T>
int64_t Tensor<T>::size(int64_t d) const {
  const int64_t n = dim();
  const int64_t i = d < 0 ? d + n : d;
  if (i < 0 || i >= n) {
    throw std::out_of_range("size(" + std::to_string(d) + ") of a tensor of shape " + shape_to_string(shape()));
  }
  return shape()[static_cast<std::size_t>(i)];
}

template <typename T>
int64_t Tensor<T>::numel() const {
  return checked(impl_).numel;
}

template <typename T>
T* Tensor<T>::data() {
  return checked(impl_).storage.get();
}

template <typename T>
const T* Tensor<T>::data() const {
  return checked(impl_).storage.get();
}

template <typename T>
std::vector<T> Tensor<T>::to_vector() const {
  return std::vector<T>(data(), data() + numel());
}

template <typename T>
T Tensor<T>::item() const {
  if (numel() != 1) throw std::logic_error("item() of a tensor of shape " + shape_to_string(shape()));
  return data()[0];
}

template <typename T>
bool Tensor<T>::requires_grad() const {
  return impl_ && impl_->requires_grad;
}

template <typename T>
Tensor<T>& Tensor<T>::set_requires_grad(bool value) {
  if (checked(impl_).grad_fn) throw std::logic_error("set_requires_grad on a non-leaf tensor");
  impl_->requires_grad = value;
  return *this;
}

template <typename T>
bool Tensor<T>::is_leaf() const {
  return !checked(impl_).grad_fn;
}

template <typename T>
const std::shared_ptr<Node<T>>& Tensor<T>::grad_fn() const {
  return checked(impl_).grad_fn;
}

template <typename T>
void Tensor<T>::set_grad_fn(std::shared_ptr<Node<T>> node) {
  checked(impl_).grad_fn = std::move(node);
  impl_->requires_grad = impl_->grad_fn != nullptr;
}

template <typename T>
Tensor<T> Tensor<T>::grad() const {
  return Tensor(checked(impl_).grad);
}

template <typename T>
void Tensor<T>::set_grad(const Tensor& g) {
  checked(impl_).grad = g.impl_;
}

template <typename T>
void Tensor<T>::zero_grad() {
  checked(impl_).grad.reset();
}

template <typename T>
Tensor<T> Tensor<T>::detach() const {
  auto impl = std::make_shared<TensorImpl<T>>();
  impl->shape = shape();
  impl->numel = impl_->numel;
  impl->storage = impl_->storage;
  return Tensor(std::move(impl));
}

template <typename T>
Tensor<T> Tensor<T>::clone() const {
  Tensor t = empty(shape());
  std::copy_n(data(), numel(), t.data());
  return t;
}

template <typename T>
Tensor<T> Tensor<T>::reshape_view(const Shape& new_shape) const {
  if (shape_numel(new_shape) != numel()) {
    throw std::invalid_argument("reshape of " + shape_to_string(shape()) + " to " + shape_to_string(new_shape));
  }
  Tensor t = detach();
  t.impl_->shape = new_shape;
  return t;
}

template class Tensor<float>;
template class Tensor<double>;

}  // namespace motion
