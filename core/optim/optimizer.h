// First-order optimizers over a module's parameters (reading p.grad()).
//
// Adam as torch.optim.Adam (bias-corrected):
//   m = b1 m + (1 - b1) g;   v = b2 v + (1 - b2) g^2
//   p -= lr / (1 - b1^t) * m / (sqrt(v) / sqrt(1 - b2^t) + eps)
// SGD with optional momentum as torch.optim.SGD:
//   buf = momentum buf + g (buf = g at the first step);  p -= lr buf
// Parameters without a gradient are skipped. Updates run without recording the graph.
#pragma once

#include <vector>

#include "core/tensor/tensor.h"

namespace motion {

template <typename T>
class Optimizer {
 public:
  explicit Optimizer(std::vector<Tensor<T>> parameters) : parameters_(std::move(parameters)) {}
  virtual ~Optimizer() = default;
  virtual void step() = 0;
  void zero_grad() {
    for (auto& p : parameters_) p.zero_grad();
  }
  const std::vector<Tensor<T>>& parameters() const { return parameters_; }

 protected:
  std::vector<Tensor<T>> parameters_;
};

struct AdamOptions {
  double lr = 1e-3;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double eps = 1e-8;
};

template <typename T>
class Adam : public Optimizer<T> {
 public:
  Adam(std::vector<Tensor<T>> parameters, AdamOptions options);
  void step() override;
  int64_t steps() const { return steps_; }
  const AdamOptions& options() const { return options_; }
  // Moment estimates, one per parameter (for checkpoints that resume training).
  std::vector<Tensor<T>>& first_moments() { return m_; }
  std::vector<Tensor<T>>& second_moments() { return v_; }
  const std::vector<Tensor<T>>& first_moments() const { return m_; }
  const std::vector<Tensor<T>>& second_moments() const { return v_; }
  void set_steps(int64_t steps) { steps_ = steps; }

 private:
  AdamOptions options_;
  int64_t steps_ = 0;
  std::vector<Tensor<T>> m_, v_;
};

struct SgdOptions {
  double lr = 1e-2;
  double momentum = 0.0;
};

template <typename T>
class Sgd : public Optimizer<T> {
 public:
  Sgd(std::vector<Tensor<T>> parameters, SgdOptions options);
  void step() override;

 private:
  SgdOptions options_;
  std::vector<Tensor<T>> momentum_buffers_;
};

}  // namespace motion
