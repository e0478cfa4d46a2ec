// The layers, optimizers and full reference networks against PyTorch
// (../shared/golden: lstm, adam, arch_*).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "core/autograd/engine.h"
#include "core/models/classifier.h"
#include "core/models/critic.h"
#include "core/models/generator.h"
#include "core/nn/layers.h"
#include "core/ops/elementwise.h"
#include "core/ops/reduction.h"
#include "core/ops/shape_ops.h"
#include "core/optim/optimizer.h"
#include "tests/support/golden.h"

namespace motion {
namespace {

using test::all_close;
using test::Golden;

// Copies every golden "param.<name>" into the module's tensor of that name,
// and checks that the module has no parameter the golden lacks.
template <typename T>
void load_golden_parameters(const Golden& golden, Module<T>& module) {
  std::size_t expected = 0;
  for (const auto& key : golden.keys()) expected += key.rfind("param.", 0) == 0 ? 1 : 0;
  const auto params = module.named_parameters();
  ASSERT_EQ(params.size(), expected) << "parameter count differs from the golden";
  for (auto [name, tensor] : params) {
    const std::string key = "param." + name;
    ASSERT_TRUE(golden.has(key)) << "golden lacks " << key;
    const Tensor<T> value = golden.tensor<T>(key);
    ASSERT_EQ(value.shape(), tensor.shape()) << name;
    std::copy_n(value.data(), value.numel(), tensor.data());
  }
}

TEST(LstmGolden, OutputsStateAndGradientsFloat64) {
  const Golden golden = Golden::load("lstm");
  Rng rng(1);
  Lstm<double> lstm(4, 3, rng);
  std::copy_n(golden.tensor<double>("W_ih").data(), 12 * 4, lstm.weight_ih.data());
  std::copy_n(golden.tensor<double>("W_hh").data(), 12 * 3, lstm.weight_hh.data());
  std::copy_n(golden.tensor<double>("b_ih").data(), 12, lstm.bias_ih.data());
  std::copy_n(golden.tensor<double>("b_hh").data(), 12, lstm.bias_hh.data());
  TensorD x = golden.tensor<double>("x");
  x.set_requires_grad(true);
  const auto out = lstm.forward(x);
  EXPECT_TRUE(all_close(out.sequence, golden.tensor<double>("y"), 1e-10, 1e-12));
  EXPECT_TRUE(all_close(out.h, golden.tensor<double>("h"), 1e-10, 1e-12));
  EXPECT_TRUE(all_close(out.c, golden.tensor<double>("c"), 1e-10, 1e-12));
  const auto grads = grad<double>({out.sequence}, {x, lstm.weight_ih, lstm.weight_hh, lstm.bias_ih, lstm.bias_hh},
                                  {golden.tensor<double>("gy")});
  EXPECT_TRUE(all_close(grads[0], golden.tensor<double>("gx"), 1e-10, 1e-12));
  EXPECT_TRUE(all_close(grads[1], golden.tensor<double>("gW_ih"), 1e-10, 1e-12));
  EXPECT_TRUE(all_close(grads[2], golden.tensor<double>("gW_hh"), 1e-10, 1e-12));
  EXPECT_TRUE(all_close(grads[3], golden.tensor<double>("gb_ih"), 1e-10, 1e-12));
  EXPECT_TRUE(all_close(grads[4], golden.tensor<double>("gb_hh"), 1e-10, 1e-12));
}

template <typename T>
void check_adam(double rtol) {
  const Golden golden = Golden::load("adam");
  const auto& attrs = golden.attrs();
  Tensor<T> p = golden.tensor<T>("p0");
  p.set_requires_grad(true);
  AdamOptions options;
  options.lr = attrs.at("lr").get<double>();
  options.beta1 = attrs.at("beta1").get<double>();
  options.beta2 = attrs.at("beta2").get<double>();
  options.eps = attrs.at("eps").get<double>();
  Adam<T> adam({p}, options);
  const Tensor<T> grads = golden.tensor<T>("grads");
  const int steps = attrs.at("steps").get<int>();
  ASSERT_EQ(grads.size(0), steps);
  for (int s = 0; s < steps; ++s) {
    p.set_grad(reshape(slice(grads, 0, s, 1), {p.numel()}).detach());
    adam.step();
  }
  EXPECT_TRUE(all_close(p.detach(), golden.tensor<T>("p3"), rtol, rtol * 1e-2));
}

TEST(AdamGolden, ThreeStepsFloat64) { check_adam<double>(1e-10); }
TEST(AdamGolden, ThreeStepsFloat32) { check_adam<float>(1e-5); }

TEST(ArchGolden, ClassifierLogits) {
  const Golden golden = Golden::load("arch_classifier_weight");
  Rng rng(7);
  Classifier<float> classifier(2, rng);
  EXPECT_EQ(classifier.parameter_count(), 4970);
  load_golden_parameters(golden, classifier);
  classifier.set_training(false);
  const TensorF logits = classifier.forward(golden.tensor<float>("x"));
  EXPECT_TRUE(all_close(logits, golden.tensor<float>("logits"), 1e-4, 1e-5));
}

TEST(ArchGolden, GeneratorOutput) {
  const Golden golden = Golden::load("arch_generator_cond");
  Rng rng(7);
  Generator<float> generator({100, 5, false}, rng);
  EXPECT_EQ(generator.parameter_count(), 646992);
  load_golden_parameters(golden, generator);
  const TensorF out = generator.forward(golden.tensor<float>("z"), golden.tensor<float>("y"));
  EXPECT_TRUE(all_close(out, golden.tensor<float>("out"), 1e-4, 1e-5));
}

TEST(ArchGolden, GeneratorParameterCountUnconditioned) {
  Rng rng(7);
  Generator<float> generator({100, 0, false}, rng);
  EXPECT_EQ(generator.parameter_count(), 639312);
}

TEST(ArchGolden, CriticScoreAndGradientPenalty) {
  const Golden golden = Golden::load("arch_critic_cond");
  Rng rng(7);
  Critic<float> critic({5, 32, 48, false}, rng);
  load_golden_parameters(golden, critic);
  const TensorF real = golden.tensor<float>("real");
  const TensorF y = golden.tensor<float>("y");
  EXPECT_TRUE(all_close(critic.forward(real, y), golden.tensor<float>("score_real"), 1e-4, 1e-5));

  const TensorF gp = gradient_penalty(critic, real, golden.tensor<float>("fake"), y, golden.tensor<float>("eps"));
  EXPECT_TRUE(all_close(gp, golden.tensor<float>("gp"), 1e-4, 1e-6));
  const auto grads = grad<float>({gp}, {critic.fc->weight, critic.c1->bias});
  EXPECT_TRUE(all_close(grads[0], golden.tensor<float>("g_gp_fc_weight"), 1e-3, 1e-6));
  EXPECT_TRUE(all_close(grads[1], golden.tensor<float>("g_gp_c1_bias"), 1e-3, 1e-6));
}

}  // namespace
}  // namespace motion
