// Adam and SGD against hand-computed steps (PyTorch's update rules).
#include "core/optim/optimizer.h"

#include <gtest/gtest.h>

#include <cmath>

namespace motion {
namespace {

TensorD parameter_with_grad(double value, double gradient) {
  TensorD p = TensorD::from_vector({1}, {value});
  p.set_requires_grad(true);
  p.set_grad(TensorD::from_vector({1}, {gradient}));
  return p;
}

TEST(OptimizerTest, AdamFirstStepMovesByLearningRate) {
  // After bias correction the first step is lr * g / (|g| + eps) = lr * sign(g).
  TensorD p = parameter_with_grad(1.0, 0.5);
  Adam<double> adam({p}, {.lr = 0.1, .beta1 = 0.9, .beta2 = 0.999, .eps = 1e-8});
  adam.step();
  EXPECT_NEAR(p.item(), 1.0 - 0.1 * 0.5 / (0.5 + 1e-8), 1e-12);
  EXPECT_EQ(adam.steps(), 1);
}

TEST(OptimizerTest, AdamSecondStepMatchesTheFormula) {
  TensorD p = parameter_with_grad(0.0, 1.0);
  Adam<double> adam({p}, {.lr = 0.01, .beta1 = 0.5, .beta2 = 0.9, .eps = 1e-8});
  adam.step();
  p.set_grad(TensorD::from_vector({1}, {-2.0}));
  adam.step();
  // m = 0.5*0.5 + 0.5*(-2) = -0.75; v = 0.9*0.1 + 0.1*4 = 0.49
  const double m_hat = -0.75 / (1 - 0.25), v_hat = 0.49 / (1 - 0.81);
  const double expected = -0.01 / (1 + 1e-8) - 0.01 * m_hat / (std::sqrt(v_hat) + 1e-8);
  EXPECT_NEAR(p.item(), expected, 1e-12);
}

TEST(OptimizerTest, SgdWithMomentum) {
  TensorD p = parameter_with_grad(1.0, 1.0);
  Sgd<double> sgd({p}, {.lr = 0.1, .momentum = 0.9});
  sgd.step();  // buf = 1
  EXPECT_NEAR(p.item(), 0.9, 1e-15);
  sgd.step();  // buf = 0.9 + 1 = 1.9
  EXPECT_NEAR(p.item(), 0.9 - 0.19, 1e-15);
}

TEST(OptimizerTest, ZeroGradClearsGradients) {
  TensorD p = parameter_with_grad(1.0, 3.0);
  Sgd<double> sgd({p}, {.lr = 0.1, .momentum = 0.0});
  sgd.zero_grad();
  sgd.step();
  EXPECT_EQ(p.item(), 1.0);
}

}  // namespace
}  // namespace motion
