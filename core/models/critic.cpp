#include "core/models/critic.h"

#include <stdexcept>
#include <string>

#include "core/autograd/engine.h"
#include "core/ops/activation.h"
#include "core/ops/broadcast.h"
#include "core/ops/elementwise.h"
#include "core/ops/normalization.h"
#include "core/ops/reduction.h"
#include "core/ops/shape_ops.h"

namespace motion {

template <typename T>
Critic<T>::Critic(CriticConfig config, Rng& rng) : config_(config) {
  if (config.cond_dim < 0 || config.frames % 8 != 0 || config.frames < 8 || config.outputs < 1) {
    throw std::invalid_argument("Critic: cond_dim >= 0, outputs >= 1 and frames a multiple of 8 are required");
  }
  const Conv1dOptions half{2, 2, 1};
  c1 = this->register_module("c1", std::make_shared<Conv1d<T>>(config.features + config.cond_dim, 96, 5, half, rng));
  c2 = this->register_module("c2", std::make_shared<Conv1d<T>>(96, 192, 5, half, rng));
  c3 = this->register_module("c3", std::make_shared<Conv1d<T>>(192, 384, 5, half, rng));
  fc = this->register_module("fc", std::make_shared<Linear<T>>(384 * (config.frames / 8), config.outputs, rng));
  if (config.batch_norm) {
    bn2 = this->register_module("bn2", std::make_shared<BatchNorm1d<T>>(192));
    bn3 = this->register_module("bn3", std::make_shared<BatchNorm1d<T>>(384));
  }
}

template <typename T>
Tensor<T> Critic<T>::forward(const Tensor<T>& x, const Tensor<T>& y) {
  if (x.dim() != 3 || x.size(1) != config_.frames || x.size(2) != config_.features) {
    throw std::invalid_argument("Critic expects (B, " + std::to_string(config_.frames) + ", " +
                                std::to_string(config_.features) + "), got " + shape_to_string(x.shape()));
  }
  const int64_t batch = x.size(0);
  Tensor<T> h = transpose(x, 1, 2);
  if (config_.cond_dim > 0) {
    if (!y.defined() || y.dim() != 2 || y.size(0) != batch || y.size(1) != config_.cond_dim) {
      throw std::invalid_argument("Critic: condition must be (B, " + std::to_string(config_.cond_dim) + ")");
    }
    const Tensor<T> y_time =
        broadcast_to(reshape(y, {batch, config_.cond_dim, 1}), {batch, config_.cond_dim, config_.frames});
    h = concat<T>({h, y_time}, 1);
  }
  const T slope = T(0.2);
  h = leaky_relu(c1->forward(h), slope);
  h = c2->forward(h);
  if (bn2) h = bn2->forward(h);
  h = leaky_relu(h, slope);
  h = c3->forward(h);
  if (bn3) h = bn3->forward(h);
  h = leaky_relu(h, slope);
  return fc->forward(reshape(h, {batch, -1}));
}

template <typename T>
Tensor<T> gradient_penalty(Critic<T>& critic, const Tensor<T>& real, const Tensor<T>& fake, const Tensor<T>& y,
                           const Tensor<T>& eps) {
  if (real.shape() != fake.shape()) throw std::invalid_argument("gradient_penalty: real and fake shapes differ");
  Tensor<T> x_hat = add(mul(eps, real.detach()), mul(add_scalar(neg(eps), T(1)), fake.detach())).detach();
  x_hat.set_requires_grad(true);
  const Tensor<T> score = critic.forward(x_hat, y);
  const Tensor<T> g = grad<T>({sum(score)}, {x_hat}, {}, /*create_graph=*/true)[0];
  return mean(square(add_scalar(l2_norm_per_sample(g), T(-1))));
}

template class Critic<float>;
template class Critic<double>;
template TensorF gradient_penalty(Critic<float>&, const TensorF&, const TensorF&, const TensorF&, const TensorF&);
template TensorD gradient_penalty(Critic<double>&, const TensorD&, const TensorD&, const TensorD&, const TensorD&);

}  // namespace motion
