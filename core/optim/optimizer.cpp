#include "core/optim/optimizer.h"

#include <cmath>
#include <stdexcept>

#include "core/autograd/grad_mode.h"
#include "core/parallel/thread_pool.h"

namespace motion {

template <typename T>
Adam<T>::Adam(std::vector<Tensor<T>> parameters, AdamOptions options)
    : Optimizer<T>(std::move(parameters)), options_(options) {
  if (!(options.lr >= 0) || !(options.beta1 >= 0 && options.beta1 < 1) || !(options.beta2 >= 0 && options.beta2 < 1) ||
      !(options.eps >= 0)) {
    throw std::invalid_argument("Adam: lr >= 0, betas in [0, 1) and eps >= 0 are required");
  }
  for (const auto& p : this->parameters_) {
    m_.push_back(Tensor<T>::zeros(p.shape()));
    v_.push_back(Tensor<T>::zeros(p.shape()));
  }
}

template <typename T>
void Adam<T>::step() {
  NoGradGuard no_grad;
  ++steps_;
  const double bias1 = 1.0 - std::pow(options_.beta1, static_cast<double>(steps_));
  const double bias2 = 1.0 - std::pow(options_.beta2, static_cast<double>(steps_));
  const T step_size = static_cast<T>(options_.lr / bias1);
  const T sqrt_bias2 = static_cast<T>(std::sqrt(bias2));
  const T b1 = static_cast<T>(options_.beta1), b2 = static_cast<T>(options_.beta2);
  const T eps = static_cast<T>(options_.eps);
  for (std::size_t i = 0; i < this->parameters_.size(); ++i) {
    Tensor<T>& p = this->parameters_[i];
    const Tensor<T> g = p.grad();
    if (!g.defined()) continue;
    auto m_all = m_[i].vec();
    auto v_all = v_[i].vec();
    auto p_all = p.vec();
    const auto g_all = g.vec();
    parallel_for_elements(p.numel(), [&](int64_t begin, int64_t end) {
      auto m = m_all.segment(begin, end - begin);
      auto v = v_all.segment(begin, end - begin);
      const auto gv = g_all.segment(begin, end - begin);
      m = b1 * m + (T(1) - b1) * gv;
      v = b2 * v + (T(1) - b2) * gv.square();
      p_all.segment(begin, end - begin) -= step_size * m / (v.sqrt() / sqrt_bias2 + eps);
    });
  }
}

template <typename T>
Sgd<T>::Sgd(std::vector<Tensor<T>> parameters, SgdOptions options)
    : Optimizer<T>(std::move(parameters)), options_(options) {
  if (!(options.lr >= 0) || !(options.momentum >= 0)) throw std::invalid_argument("SGD: lr and momentum must be >= 0");
  momentum_buffers_.resize(this->parameters_.size());
}

template <typename T>
void Sgd<T>::step() {
  NoGradGuard no_grad;
  const T lr = static_cast<T>(options_.lr), momentum = static_cast<T>(options_.momentum);
  for (std::size_t i = 0; i < this->parameters_.size(); ++i) {
    Tensor<T>& p = this->parameters_[i];
    const Tensor<T> g = p.grad();
    if (!g.defined()) continue;
    if (momentum == T(0)) {
      p.vec() -= lr * g.vec();
      continue;
    }
    Tensor<T>& buf = momentum_buffers_[i];
    if (!buf.defined()) {
      buf = g.clone();
    } else {
      buf.vec() = momentum * buf.vec() + g.vec();
    }
    p.vec() -= lr * buf.vec();
  }
}

template class Adam<float>;
template class Adam<double>;
template class Sgd<float>;
template class Sgd<double>;

}  // namespace motion
