// A dense, contiguous, row-major tensor with reverse-mode autodiff hooks.
//
// Tensor<T> is a cheap handle (shared_ptr) onto an implementation holding the
// shape, the storage and, for tensors produced by differentiable ops while
// grad mode is on, the graph node (grad_fn) that produced it. Views made by
// reshape() and detach() share storage. All tensors are contiguous; there are
// no strides. T is float (models) or double (gradient checks).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace motion {

using Shape = std::vector<int64_t>;

int64_t shape_numel(const Shape& shape);
std::string shape_to_string(const Shape& shape);

template <typename T>
class Node;

template <typename T>
struct TensorImpl;

template <typename T>
class Tensor {
 public:
  using Scalar = T;
  using Vector = Eigen::Array<T, Eigen::Dynamic, 1>;
  using VectorMap = Eigen::Map<Vector>;
  using ConstVectorMap = Eigen::Map<const Vector>;

  Tensor() = default;  // undefined tensor (no shape, no data)

  static Tensor empty(const Shape& shape);  // uninitialised values
  static Tensor zeros(const Shape& shape);
  static Tensor ones(const Shape& shape);
  static Tensor full(const Shape& shape, T value);
  static Tensor scalar(T value);  // shape {}
  static Tensor from_vector(const Shape& shape, std::vector<T> values);

  bool defined() const { return impl_ != nullptr; }
  const Shape& shape() const;
  int64_t dim() const { return static_cast<int64_t>(shape().size()); }
  int64_t size(int64_t d) const;  // negative d counts from the end
  int64_t numel() const;

  T* data();
  const T* data() const;
  VectorMap vec() { return VectorMap(data(), numel()); }
  ConstVectorMap vec() const { return ConstVectorMap(data(), numel()); }
  std::vector<T> to_vector() const;
  T item() const;  // the single value of a one-element tensor

  // Autograd.
  bool requires_grad() const;
  Tensor& set_requires_grad(bool value);  // only on leaves
  bool is_leaf() const;
  const std::shared_ptr<Node<T>>& grad_fn() const;
  void set_grad_fn(std::shared_ptr<Node<T>> node);  // used by ops
  Tensor grad() const;                              // accumulated by backward(); undefined before
  void set_grad(const Tensor& g);
  void zero_grad();

  Tensor detach() const;                          // same storage, no graph
  Tensor clone() const;                           // new storage, no graph
  Tensor reshape_view(const Shape& shape) const;  // same storage, no graph

  // Identity of the underlying implementation (for graph bookkeeping).
  const TensorImpl<T>* impl() const { return impl_.get(); }
  // How many handles share this tensor (1: this is the only one).
  long use_count() const { return impl_.use_count(); }
  bool same(const Tensor& other) const { return impl_ == other.impl_; }

 private:
  explicit Tensor(std::shared_ptr<TensorImpl<T>> impl) : impl_(std::move(impl)) {}
  std::shared_ptr<TensorImpl<T>> impl_;
};

template <typename T>
struct TensorImpl {
  Shape shape;
  int64_t numel = 0;
  std::shared_ptr<T[]> storage;
  bool requires_grad = false;
  std::shared_ptr<Node<T>> grad_fn;
  std::shared_ptr<TensorImpl<T>> grad;  // leaves only
};

using TensorF = Tensor<float>;
using TensorD = Tensor<double>;

extern template class Tensor<float>;
extern template class Tensor<double>;

}  // namespace motion
