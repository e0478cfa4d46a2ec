// Layers: parameter names and shapes, PyTorch-default initialisation bounds,
// and first/second-order finite-difference checks of each layer's forward
// with respect to its input and parameters (float64).
#include "core/nn/layers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/ops/elementwise.h"
#include "core/ops/gemm_invariant.h"
#include "core/ops/polyphase_conv1d.h"
#include "core/ops/shape_ops.h"
#include "core/parallel/thread_pool.h"
#include "tests/support/gradcheck.h"

namespace motion {
namespace {

using test::gradients_are_correct;
using test::random_uniform;
using Inputs = std::vector<TensorD>;

TEST(LayersTest, LinearParameterNamesShapesAndInitBounds) {
  Rng rng(1);
  Linear<float> layer(64, 10, rng);
  const auto named = layer.named_parameters();
  ASSERT_EQ(named.size(), 2u);
  EXPECT_EQ(named[0].first, "weight");
  EXPECT_EQ(named[0].second.shape(), (Shape{10, 64}));
  EXPECT_EQ(named[1].first, "bias");
  const float bound = 1.0f / std::sqrt(64.0f);
  for (int64_t i = 0; i < layer.weight.numel(); ++i) EXPECT_LE(std::abs(layer.weight.data()[i]), bound);
  EXPECT_GT(layer.weight.vec().cwiseAbs().maxCoeff(), 0.8f * bound);  // not all tiny: the bound is used
}

TEST(LayersTest, Conv1dFanInIsChannelsTimesKernel) {
  Rng rng(2);
  Conv1d<float> layer(16, 32, 3, {}, rng);
  EXPECT_EQ(layer.weight.shape(), (Shape{32, 16, 3}));
  const float bound = 1.0f / std::sqrt(48.0f);
  EXPECT_LE(layer.weight.vec().cwiseAbs().maxCoeff(), bound);
  EXPECT_LE(layer.bias.vec().cwiseAbs().maxCoeff(), bound);
}

TEST(LayersTest, BatchNormHasRunningBuffers) {
  BatchNorm1d<float> bn(8);
  const auto buffers = bn.named_buffers();
  ASSERT_EQ(buffers.size(), 2u);
  EXPECT_EQ(buffers[0].first, "running_mean");
  EXPECT_EQ(buffers[1].first, "running_var");
}

TEST(LayersGradcheck, Linear) {
  Rng rng(3);
  Linear<double> layer(4, 3, rng);
  std::mt19937_64 data(4);
  EXPECT_TRUE(gradients_are_correct(
      [&layer](const Inputs& in) {
        layer.weight = in[1];
        layer.bias = in[2];
        return layer.forward(in[0]);
      },
      {random_uniform({5, 4}, data), layer.weight, layer.bias}));
}

TEST(LayersGradcheck, Conv1dWithDilationAndPadding) {
  Rng rng(5);
  Conv1d<double> layer(2, 3, 3, {1, 2, 2}, rng);
  std::mt19937_64 data(6);
  EXPECT_TRUE(gradients_are_correct(
      [&layer](const Inputs& in) {
        layer.weight = in[1];
        layer.bias = in[2];
        return layer.forward(in[0]);
      },
      {random_uniform({2, 2, 7}, data), layer.weight, layer.bias}));
}

// Over an input upsampled x2 the layer takes the polyphase form at one and
// two threads, except inside a BatchInvariantGemm, where it is the direct
// form bit for bit.
TEST(LayersTest, Conv1dOverAnUpsampledInputTakesThePolyphaseFormOutsideServedArithmetic) {
  Rng rng(9);
  Conv1d<float> layer(6, 4, 5, {1, 2, 1, 2}, rng);
  std::mt19937_64 data(10);
  const TensorD x64 = random_uniform({16, 6, 4}, data);  // 64 columns: the polyphase form's smallest
  TensorF x = TensorF::empty(x64.shape());
  for (int64_t i = 0; i < x.numel(); ++i) x.data()[i] = static_cast<float>(x64.data()[i]);
  const TensorF reshaped_bias = reshape(layer.bias, {1, 4, 1});
  TensorF served, polyphase;
  const int threads = num_threads();
  set_num_threads(1);
  {
    const BatchInvariantGemm invariant;
    served = layer.forward(x);
    const TensorF direct = add(conv1d(x, layer.weight, layer.options), reshaped_bias);
    for (int64_t i = 0; i < served.numel(); ++i) ASSERT_EQ(served.data()[i], direct.data()[i]) << i;
  }
  polyphase = layer.forward(x);
  set_num_threads(2);
  const TensorF two_threads = layer.forward(x);
  const TensorF expected_two = add(conv1d_upsampled2(x, layer.weight, 2), reshaped_bias);
  set_num_threads(threads);
  for (int64_t i = 0; i < two_threads.numel(); ++i) ASSERT_EQ(two_threads.data()[i], expected_two.data()[i]) << i;
  set_num_threads(1);
  const TensorF expected = add(conv1d_upsampled2(x, layer.weight, 2), reshaped_bias);
  set_num_threads(threads);
  ASSERT_EQ(polyphase.shape(), served.shape());
  for (int64_t i = 0; i < polyphase.numel(); ++i) {
    ASSERT_EQ(polyphase.data()[i], expected.data()[i]) << i;
    EXPECT_NEAR(polyphase.data()[i], served.data()[i], 1e-5) << i;
  }
}

TEST(LayersGradcheck, Conv1dOverAnUpsampledInput) {
  const int threads = num_threads();
  set_num_threads(1);  // the polyphase form's
  Rng rng(11);
  Conv1d<double> layer(2, 3, 5, {1, 2, 1, 2}, rng);
  std::mt19937_64 data(12);
  EXPECT_TRUE(gradients_are_correct(
      [&layer](const Inputs& in) {
        layer.weight = in[1];
        layer.bias = in[2];
        return layer.forward(in[0]);
      },
      {random_uniform({16, 2, 4}, data), layer.weight, layer.bias}));
  set_num_threads(threads);
}

TEST(LayersGradcheck, Lstm) {
  Rng rng(7);
  Lstm<double> lstm(3, 4, rng);
  std::mt19937_64 data(8);
  EXPECT_TRUE(gradients_are_correct(
      [&lstm](const Inputs& in) {
        lstm.weight_ih = in[1];
        lstm.weight_hh = in[2];
        lstm.bias_ih = in[3];
        return lstm.forward(in[0]).sequence;
      },
      {random_uniform({2, 5, 3}, data), lstm.weight_ih, lstm.weight_hh, lstm.bias_ih}));
}

}  // namespace
}  // namespace motion
