#include "core/models/generator.h"

#include <stdexcept>
#include <string>

#include "core/ops/activation.h"
#include "core/ops/shape_ops.h"

namespace motion {

namespace {
constexpr float kSlope = 0.2f;
}

template <typename T>
Generator<T>::Generator(GeneratorConfig config, Rng& rng) : config_(config) {
  if (config.z_dim < 1 || config.cond_dim < 0) throw std::invalid_argument("Generator: z_dim >= 1, cond_dim >= 0");
  // Each convolution runs over its input upsampled x2 (nearest), fused into the convolution.
  const Conv1dOptions same{1, 2, 1, 2};
  fc = this->register_module("fc", std::make_shared<Linear<T>>(config.z_dim + config.cond_dim, 384 * 4, rng));
  c1 = this->register_module("c1", std::make_shared<Conv1d<T>>(384, 192, 5, same, rng));
  c2 = this->register_module("c2", std::make_shared<Conv1d<T>>(192, 96, 5, same, rng));
  const int64_t out_channels = config.rigid_output ? kRigidOutputParameters : 48;
  c3 = this->register_module("c3", std::make_shared<Conv1d<T>>(96, out_channels, 5, same, rng));
  if (config.rigid_output)
    rigid =
        this->register_module("rigid", std::make_shared<RigidMarkerOutput<T>>(
                                           config.grounded_toes, config.hands_within_reach, config.legs_within_reach));
  if (config.batch_norm) {
    bn1 = this->register_module("bn1", std::make_shared<BatchNorm1d<T>>(192));
    bn2 = this->register_module("bn2", std::make_shared<BatchNorm1d<T>>(96));
  }
}

template <typename T>
Tensor<T> Generator<T>::forward(const Tensor<T>& z, const Tensor<T>& y) {
  if (z.dim() != 2 || z.size(1) != config_.z_dim) {
    throw std::invalid_argument("Generator: z must be (B, " + std::to_string(config_.z_dim) + "), got " +
                                shape_to_string(z.shape()));
  }
  Tensor<T> input = z;
  if (config_.cond_dim > 0) {
    if (!y.defined() || y.dim() != 2 || y.size(0) != z.size(0) || y.size(1) != config_.cond_dim) {
      throw std::invalid_argument("Generator: condition must be (B, " + std::to_string(config_.cond_dim) + ")");
    }
    input = concat<T>({z, y}, 1);
  }
  const T slope = static_cast<T>(kSlope);
  Tensor<T> h = reshape(leaky_relu(fc->forward(input), slope), {z.size(0), 384, 4});
  h = c1->forward(h);
  if (bn1) h = bn1->forward(h);
  h = leaky_relu(h, slope);
  h = c2->forward(h);
  if (bn2) h = bn2->forward(h);
  h = leaky_relu(h, slope);
  h = transpose(c3->forward(h), 1, 2);
  return rigid ? rigid->forward(h) : h;
}

template class Generator<float>;
template class Generator<double>;

}  // namespace motion
