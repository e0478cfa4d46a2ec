// The engine's ops and gradients against PyTorch 1.13 (../shared/golden).
//
// Each case runs in float64 (expected to agree to about 1e-10 relative) and
// in float32 (about 1e-5 relative), from the same float64 reference values.
// Gradients follow the README: gx, gw, ... = d<y, gy>/d(x, w, ...), i.e.
// grad({y}, {x, w, ...}, {gy}).
//
// Set MOTION_GOLDEN_VERBOSE=1 to print the observed error of every comparison.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/ops/ops.h"
#include "tests/support/golden.h"

namespace motion {
namespace {

using test::all_close;
using test::Golden;

template <typename T>
struct Tolerance;
template <>
struct Tolerance<double> {
  static constexpr double kRelative = 1e-10;
  static constexpr double kAbsolute = 1e-12;
  static constexpr const char* kName = "float64";
};
template <>
struct Tolerance<float> {
  static constexpr double kRelative = 1e-5;
  static constexpr double kAbsolute = 1e-6;
  static constexpr const char* kName = "float32";
};

bool verbose() {
  const char* flag = std::getenv("MOTION_GOLDEN_VERBOSE");
  return flag != nullptr && flag[0] != '\0' && std::string(flag) != "0";
}

// Expects `actual` to match the golden tensor `key` within the tolerance of T.
template <typename T>
void expect_matches_golden(const Golden& golden, const std::string& key, const Tensor<T>& actual) {
  // The golden files print about 12 significant digits, so an element much
  // smaller than the tensor's largest is only known to ~1e-12 of that scale:
  // the absolute tolerance is the relative one times the tensor's max |e|.
  const Tensor<T> expected = golden.tensor<T>(key);
  const double scale = expected.numel() > 0 ? static_cast<double>(expected.vec().cwiseAbs().maxCoeff()) : 0.0;
  const double atol = std::max(Tolerance<T>::kAbsolute, Tolerance<T>::kRelative * scale);
  const ::testing::AssertionResult close = all_close(actual, expected, Tolerance<T>::kRelative, atol);
  EXPECT_TRUE(close) << golden.name() << " \"" << key << "\" in " << Tolerance<T>::kName;
  if (verbose()) {
    std::cout << "[golden] " << golden.name() << " " << key << " " << Tolerance<T>::kName << ": " << close.message()
              << "\n";
  }
}

// A golden tensor as a leaf that requires grad.
template <typename T>
Tensor<T> leaf(const Golden& golden, const std::string& key) {
  Tensor<T> t = golden.tensor<T>(key);
  t.set_requires_grad(true);
  return t;
}

template <typename T>
class OpsGoldenTest : public ::testing::Test {};

class TypeNames {
 public:
  template <typename T>
  static std::string GetName(int) {
    return Tolerance<T>::kName;
  }
};

using Precisions = ::testing::Types<double, float>;
TYPED_TEST_SUITE(OpsGoldenTest, Precisions, TypeNames);

// ---------------------------------------------------------------------------
// conv1d with bias, for every stride / padding / dilation case.

template <typename T>
void check_conv1d(const std::string& name) {
  const Golden golden = Golden::load(name);
  Conv1dOptions options;
  options.stride = golden.attrs().at("stride").get<int64_t>();
  options.padding = golden.attrs().at("padding").get<int64_t>();
  options.dilation = golden.attrs().at("dilation").get<int64_t>();
  const Tensor<T> x = leaf<T>(golden, "x");
  const Tensor<T> w = leaf<T>(golden, "w");
  const Tensor<T> b = leaf<T>(golden, "b");
  const Tensor<T> y = add(conv1d(x, w, options), reshape(b, {1, b.numel(), 1}));
  expect_matches_golden(golden, "y", y);
  const std::vector<Tensor<T>> grads = grad<T>({y}, {x, w, b}, {golden.tensor<T>("gy")});
  expect_matches_golden(golden, "gx", grads[0]);
  expect_matches_golden(golden, "gw", grads[1]);
  expect_matches_golden(golden, "gb", grads[2]);
}

class Conv1dGoldenTest : public ::testing::TestWithParam<std::string> {};

TEST_P(Conv1dGoldenTest, Float64) { check_conv1d<double>(GetParam()); }
TEST_P(Conv1dGoldenTest, Float32) { check_conv1d<float>(GetParam()); }

INSTANTIATE_TEST_SUITE_P(Cases, Conv1dGoldenTest, ::testing::Values("conv1d_0", "conv1d_1", "conv1d_2", "conv1d_3"),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

// ---------------------------------------------------------------------------
// Single-input ops on (B, C, T): y = f(x), gx = d<y, gy>/dx.

enum class SingleInputOp { kRelu, kLeakyRelu02, kTanh, kMaxPool2, kUpsampleNearest2 };

struct SingleInputCase {
  const char* golden;
  const char* test_name;
  SingleInputOp op;
};

template <typename T>
Tensor<T> apply(SingleInputOp op, const Tensor<T>& x) {
  switch (op) {
    case SingleInputOp::kRelu:
      return relu(x);
    case SingleInputOp::kLeakyRelu02:
      return leaky_relu(x, T(0.2));
    case SingleInputOp::kTanh:
      return tanh(x);
    case SingleInputOp::kMaxPool2:
      return max_pool1d(x, 2, 2);
    case SingleInputOp::kUpsampleNearest2:
      return upsample_nearest1d(x, 2);
  }
  throw std::logic_error("unknown op");
}

template <typename T>
void check_single_input(const SingleInputCase& c) {
  const Golden golden = Golden::load(c.golden);
  const Tensor<T> x = leaf<T>(golden, "x");
  const Tensor<T> y = apply(c.op, x);
  expect_matches_golden(golden, "y", y);
  const std::vector<Tensor<T>> grads = grad<T>({y}, {x}, {golden.tensor<T>("gy")});
  expect_matches_golden(golden, "gx", grads[0]);
}

class SingleInputGoldenTest : public ::testing::TestWithParam<SingleInputCase> {};

TEST_P(SingleInputGoldenTest, Float64) { check_single_input<double>(GetParam()); }
TEST_P(SingleInputGoldenTest, Float32) { check_single_input<float>(GetParam()); }

INSTANTIATE_TEST_SUITE_P(
    Cases, SingleInputGoldenTest,
    ::testing::Values(SingleInputCase{"relu", "relu", SingleInputOp::kRelu},
                      SingleInputCase{"leaky_relu_0.2", "leaky_relu_0_2", SingleInputOp::kLeakyRelu02},
                      SingleInputCase{"tanh", "tanh", SingleInputOp::kTanh},
                      SingleInputCase{"max_pool1d_2", "max_pool1d_2", SingleInputOp::kMaxPool2},
                      SingleInputCase{"upsample_nearest_2", "upsample_nearest_2", SingleInputOp::kUpsampleNearest2}),
    [](const ::testing::TestParamInfo<SingleInputCase>& info) { return info.param.test_name; });

// ---------------------------------------------------------------------------

TYPED_TEST(OpsGoldenTest, Linear) {
  using T = TypeParam;
  const Golden golden = Golden::load("linear");
  const Tensor<T> x = leaf<T>(golden, "x");
  const Tensor<T> w = leaf<T>(golden, "w");
  const Tensor<T> b = leaf<T>(golden, "b");
  const Tensor<T> y = linear(x, w, b);
  expect_matches_golden(golden, "y", y);
  const std::vector<Tensor<T>> grads = grad<T>({y}, {x, w, b}, {golden.tensor<T>("gy")});
  expect_matches_golden(golden, "gx", grads[0]);
  expect_matches_golden(golden, "gw", grads[1]);
  expect_matches_golden(golden, "gb", grads[2]);
}

TYPED_TEST(OpsGoldenTest, CrossEntropy) {
  using T = TypeParam;
  const Golden golden = Golden::load("cross_entropy");
  ASSERT_EQ(golden.attrs().at("reduction").get<std::string>(), "mean");
  Tensor<T> logits = leaf<T>(golden, "logits");
  const std::vector<int64_t> labels = golden.int_vector("labels");
  const Tensor<T> loss = cross_entropy(logits, labels);
  expect_matches_golden(golden, "loss", loss);
  backward(loss);  // through backward() rather than grad(): the same gradient
  expect_matches_golden(golden, "glogits", logits.grad());
}

TYPED_TEST(OpsGoldenTest, BatchNorm1dTraining) {
  using T = TypeParam;
  const Golden golden = Golden::load("batch_norm1d_train");
  const Tensor<T> x = leaf<T>(golden, "x");
  const Tensor<T> gamma = leaf<T>(golden, "gamma");
  const Tensor<T> beta = leaf<T>(golden, "beta");
  const int64_t channels = x.size(1);
  BatchNormState<T> state;
  state.running_mean = Tensor<T>::zeros({channels});
  state.running_var = Tensor<T>::ones({channels});
  state.eps = static_cast<T>(golden.attrs().at("eps").get<double>());
  const Tensor<T> y = batch_norm1d(x, gamma, beta, state, /*training=*/true);
  expect_matches_golden(golden, "y", y);
  const std::vector<Tensor<T>> grads = grad<T>({y}, {x, gamma, beta}, {golden.tensor<T>("gy")});
  expect_matches_golden(golden, "gx", grads[0]);
  expect_matches_golden(golden, "ggamma", grads[1]);
  expect_matches_golden(golden, "gbeta", grads[2]);
}

// ---------------------------------------------------------------------------
// WGAN-GP penalty on a small critic: a double backward through conv1d,
// leaky_relu, reshape, linear and the per-sample norm.

template <typename T>
struct SmallCritic {
  Tensor<T> c1_w, c1_b, fc_w, fc_b;

  explicit SmallCritic(const Golden& golden)
      : c1_w(leaf<T>(golden, "c1_w")),
        c1_b(leaf<T>(golden, "c1_b")),
        fc_w(leaf<T>(golden, "fc_w")),
        fc_b(leaf<T>(golden, "fc_b")) {}

  std::vector<Tensor<T>> parameters() const { return {c1_w, c1_b, fc_w, fc_b}; }

  // x: (B, T, D) -> score (B, 1)
  Tensor<T> operator()(const Tensor<T>& x) const {
    Conv1dOptions options;
    options.stride = 2;
    options.padding = 1;
    const Tensor<T> channels_first = transpose(x, 1, 2);  // (B, D, T)
    const Tensor<T> conv = add(conv1d(channels_first, c1_w, options), reshape(c1_b, {1, c1_b.numel(), 1}));
    const Tensor<T> hidden = leaky_relu(conv, T(0.2));
    const Tensor<T> flat = reshape(hidden, {hidden.size(0), -1});  // channel-major (C, T) flattening
    return linear(flat, fc_w, fc_b);
  }
};

// gp = mean((||d sum(critic(xh)) / d xh||_2 - 1)^2) with xh = eps real + (1 - eps) fake.
template <typename T>
Tensor<T> gradient_penalty(const Golden& golden, const SmallCritic<T>& critic) {
  const Tensor<T> eps = golden.tensor<T>("eps");  // (B, 1, 1)
  const Tensor<T> real = golden.tensor<T>("real");
  const Tensor<T> fake = golden.tensor<T>("fake");
  Tensor<T> interpolated = add(mul(eps, real), mul(add_scalar(neg(eps), T(1)), fake));
  interpolated.set_requires_grad(true);
  const Tensor<T> score = sum(critic(interpolated));
  const Tensor<T> grad_x = grad<T>({score}, {interpolated}, {}, /*create_graph=*/true)[0];
  EXPECT_EQ(grad_x.shape(), interpolated.shape());
  EXPECT_TRUE(grad_x.requires_grad()) << "create_graph must give a differentiable gradient";
  return mean(square(add_scalar(l2_norm_per_sample(grad_x), T(-1))));
}

TYPED_TEST(OpsGoldenTest, GradientPenaltyWithGrad) {
  using T = TypeParam;
  const Golden golden = Golden::load("gradient_penalty_small");
  const SmallCritic<T> critic(golden);
  const Tensor<T> gp = gradient_penalty(golden, critic);
  expect_matches_golden(golden, "gp", gp);
  const std::vector<Tensor<T>> grads = grad<T>({gp}, critic.parameters());
  expect_matches_golden(golden, "g_c1_w", grads[0]);
  expect_matches_golden(golden, "g_c1_b", grads[1]);
  expect_matches_golden(golden, "g_fc_w", grads[2]);
  expect_matches_golden(golden, "g_fc_b", grads[3]);
}

TYPED_TEST(OpsGoldenTest, GradientPenaltyWithBackward) {
  using T = TypeParam;
  const Golden golden = Golden::load("gradient_penalty_small");
  const SmallCritic<T> critic(golden);
  const Tensor<T> gp = gradient_penalty(golden, critic);
  backward(gp);
  expect_matches_golden(golden, "g_c1_w", critic.c1_w.grad());
  expect_matches_golden(golden, "g_fc_w", critic.fc_w.grad());
  // Neither bias affects grad_x (leaky_relu's derivative is piecewise
  // constant, the last bias is added after everything), so the penalty's
  // graph never reaches them: backward() leaves their gradients undefined,
  // and the golden file stores zeros.
  const auto grad_or_zeros = [](const Tensor<T>& p) {
    const Tensor<T> g = p.grad();
    return g.defined() ? g : Tensor<T>::zeros(p.shape());
  };
  expect_matches_golden(golden, "g_c1_b", grad_or_zeros(critic.c1_b));
  expect_matches_golden(golden, "g_fc_b", grad_or_zeros(critic.fc_b));
}

// ---------------------------------------------------------------------------
// The comparison itself must be able to fail.

TYPED_TEST(OpsGoldenTest, PerturbedGoldenFailsAllClose) {
  using T = TypeParam;
  const Golden golden = Golden::load("conv1d_0");
  const Tensor<T> x = golden.tensor<T>("x");
  const Tensor<T> w = golden.tensor<T>("w");
  Conv1dOptions options;
  options.padding = 1;
  const Tensor<T> b = golden.tensor<T>("b");
  const Tensor<T> y = add(conv1d(x, w, options), reshape(b, {1, b.numel(), 1}));
  const double rtol = Tolerance<T>::kRelative, atol = Tolerance<T>::kAbsolute;
  const Tensor<T> expected = golden.tensor<T>("y");
  ASSERT_TRUE(all_close(y, expected, rtol, atol));

  // One element off by 100x the relative tolerance.
  constexpr int64_t kPerturbed = 17;
  Tensor<T> perturbed = expected.clone();
  perturbed.data()[kPerturbed] += static_cast<T>(100 * rtol * (std::abs(perturbed.data()[kPerturbed]) + 1));
  const ::testing::AssertionResult result = all_close(y, perturbed, rtol, atol);
  EXPECT_FALSE(result);
  EXPECT_NE(std::string(result.message()).find("1 of 88 elements differ"), std::string::npos) << result.message();
  EXPECT_NE(std::string(result.message()).find("flat index 17 (0, 1, 6)"), std::string::npos) << result.message();

  // Another golden tensor of the same shape (the gradient gy) is far off.
  EXPECT_FALSE(all_close(y, golden.tensor<T>("gy"), rtol, atol));

  // A NaN never compares close, not even to a NaN.
  Tensor<T> with_nan = y.clone();
  with_nan.data()[3] = std::numeric_limits<T>::quiet_NaN();
  EXPECT_FALSE(all_close(with_nan, expected, rtol, atol));
  EXPECT_FALSE(all_close(with_nan, with_nan, rtol, atol));

  // Same values in another shape.
  EXPECT_FALSE(all_close(y.reshape_view({8, 11}), expected, rtol, atol));
  EXPECT_FALSE(all_close(Tensor<T>(), expected, rtol, atol));
}

// ---------------------------------------------------------------------------
// The loader.

TEST(GoldenLoaderTest, ReadsShapesValuesAndAttributes) {
  const Golden golden = Golden::load("conv1d_1");
  EXPECT_EQ(golden.name(), "conv1d_1");
  EXPECT_EQ(golden.attrs().at("stride").get<int64_t>(), 2);
  EXPECT_TRUE(golden.has("gw"));
  EXPECT_FALSE(golden.has("no_such_tensor"));
  EXPECT_EQ(golden.shape("y"), (Shape{2, 4, 7}));
  EXPECT_EQ(golden.keys(), (std::vector<std::string>{"b", "gb", "gw", "gx", "gy", "w", "x", "y"}));
  const TensorD x = golden.tensor<double>("x");
  ASSERT_EQ(x.shape(), (Shape{2, 3, 11}));
  EXPECT_EQ(x.data()[0], golden.values("x")[0]);
  EXPECT_EQ(golden.tensor<float>("x").data()[5], static_cast<float>(golden.values("x")[5]));
  EXPECT_THROW(golden.tensor<double>("no_such_tensor"), std::out_of_range);
}

TEST(GoldenLoaderTest, ScalarsAndIntegerTensors) {
  const Golden golden = Golden::load("cross_entropy");
  EXPECT_EQ(golden.shape("loss"), Shape{});
  EXPECT_EQ(golden.tensor<double>("loss").numel(), 1);
  const std::vector<int64_t> labels = golden.int_vector("labels");
  ASSERT_EQ(labels.size(), 4u);
  for (int64_t label : labels) {
    EXPECT_GE(label, 0);
    EXPECT_LT(label, 5);
  }
  EXPECT_THROW(golden.int_vector("logits"), std::runtime_error);
}

TEST(GoldenLoaderTest, MissingFileThrows) { EXPECT_THROW(Golden::load("no_such_golden"), std::runtime_error); }

TEST(GoldenLoaderTest, LargeArchitectureFileLoads) {
  const Golden golden = Golden::load("arch_generator_cond");
  EXPECT_FALSE(golden.keys().empty());
  int64_t total = 0;
  for (const std::string& key : golden.keys()) total += static_cast<int64_t>(golden.values(key).size());
  EXPECT_GT(total, 100000);
}

}  // namespace
}  // namespace motion
