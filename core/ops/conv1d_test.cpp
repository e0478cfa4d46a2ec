// conv1d and its two gradient ops: shapes, a hand-computed value, and
// first/second-order finite-difference checks over strides, paddings and
// dilations (the gradient ops are ops of their own, differentiated again by
// the WGAN-GP penalty).
#include "core/ops/conv1d.h"

#include <gtest/gtest.h>

#include <random>

#include "core/ops/pooling.h"
#include "tests/support/gradcheck.h"

namespace motion {
namespace {

using test::gradients_are_correct;
using test::random_uniform;
using Inputs = std::vector<TensorD>;

TEST(Conv1dTest, OutputLength) {
  EXPECT_EQ(conv1d_output_length(32, 3, {1, 1, 1}), 32);
  EXPECT_EQ(conv1d_output_length(32, 3, {2, 1, 1}), 16);
  EXPECT_EQ(conv1d_output_length(32, 3, {1, 2, 2}), 32);
  EXPECT_EQ(conv1d_output_length(2, 5, {1, 0, 1}), 0);
}

TEST(Conv1dTest, HandComputedValue) {
  // x = [1 2 3 4], w = [1 0 -1], padding 1: y[t] = x[t-1] - x[t+1].
  const TensorD x = TensorD::from_vector({1, 1, 4}, {1, 2, 3, 4});
  const TensorD w = TensorD::from_vector({1, 1, 3}, {1, 0, -1});
  const TensorD y = conv1d(x, w, {1, 1, 1});
  ASSERT_EQ(y.shape(), (Shape{1, 1, 4}));
  EXPECT_EQ(test::to_vector(y), (std::vector<double>{-2, -2, -2, 3}));
}

// y[b, o, t] = sum over c, k of w[o, c, k] x[b, c, t*s + k*d - p] (zero outside x), by direct loops.
// Calls visit(b, f, t, c, k, i) for every tap of the convolution whose input
// index i = t*s + k*d - p lies inside [0, length): the definition, loop by loop.
template <typename Visit>
void for_each_tap(int64_t batch, int64_t outs, int64_t out_length, int64_t channels, int64_t kernel, int64_t length,
                  const Conv1dOptions& o, Visit visit) {
  for (int64_t b = 0; b < batch; ++b)
    for (int64_t f = 0; f < outs; ++f)
      for (int64_t t = 0; t < out_length; ++t)
        for (int64_t c = 0; c < channels; ++c)
          for (int64_t k = 0; k < kernel; ++k) {
            const int64_t i = t * o.stride + k * o.dilation - o.padding;
            if (i >= 0 && i < length) visit(b, f, t, c, k, i);
          }
}

std::vector<double> direct_conv1d(const TensorD& x, const TensorD& w, const Conv1dOptions& o) {
  const int64_t batch = x.size(0), channels = x.size(1), length = x.size(2);
  const int64_t outs = w.size(0), kernel = w.size(2), out_length = conv1d_output_length(length, kernel, o);
  std::vector<double> y(static_cast<std::size_t>(batch * outs * out_length), 0.0);
  for_each_tap(batch, outs, out_length, channels, kernel, length, o,
               [&](int64_t b, int64_t f, int64_t t, int64_t c, int64_t k, int64_t i) {
                 y[static_cast<std::size_t>((b * outs + f) * out_length + t)] +=
                     w.data()[(f * channels + c) * kernel + k] * x.data()[(b * channels + c) * length + i];
               });
  return y;
}

// Paddings wider than the kernel's reach, strides longer than the kernel: whole rows of patches fall outside x.
TEST(Conv1dTest, MatchesDirectLoopsWherePatchesLeaveTheInput) {
  for (const Conv1dOptions o : {Conv1dOptions{1, 4, 1}, Conv1dOptions{3, 5, 1}, Conv1dOptions{2, 3, 2},
                                Conv1dOptions{4, 0, 1}, Conv1dOptions{1, 0, 3}}) {
    std::mt19937_64 rng(static_cast<uint64_t>(o.stride * 100 + o.padding * 10 + o.dilation));
    const TensorD x = random_uniform({3, 4, 7}, rng);
    const TensorD w = random_uniform({5, 4, 3}, rng);
    const TensorD y = conv1d(x, w, o);
    const std::vector<double> expected = direct_conv1d(x, w, o);
    ASSERT_EQ(static_cast<std::size_t>(y.numel()), expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i) {
      ASSERT_NEAR(y.data()[i], expected[i], 1e-12) << "stride " << o.stride << " padding " << o.padding << " at " << i;
    }
    EXPECT_TRUE(gradients_are_correct([o](const Inputs& in) { return conv1d(in[0], in[1], o); }, {x, w}));
  }
}

TEST(Conv1dTest, RejectsMismatchedChannels) {
  const TensorD x = TensorD::zeros({1, 2, 8});
  const TensorD w = TensorD::zeros({4, 3, 3});
  EXPECT_THROW(conv1d(x, w, {}), std::invalid_argument);
}

struct Conv1dCase {
  int64_t stride, padding, dilation, length, kernel;
};

class Conv1dGradcheck : public ::testing::TestWithParam<Conv1dCase> {};

TEST_P(Conv1dGradcheck, Conv1d) {
  const Conv1dCase c = GetParam();
  const Conv1dOptions o{c.stride, c.padding, c.dilation};
  std::mt19937_64 rng(21);
  const TensorD x = random_uniform({2, 3, c.length}, rng);
  const TensorD w = random_uniform({4, 3, c.kernel}, rng);
  EXPECT_TRUE(gradients_are_correct([o](const Inputs& in) { return conv1d(in[0], in[1], o); }, {x, w}));
}

TEST_P(Conv1dGradcheck, BackwardInput) {
  const Conv1dCase c = GetParam();
  const Conv1dOptions o{c.stride, c.padding, c.dilation};
  std::mt19937_64 rng(22);
  const int64_t out = conv1d_output_length(c.length, c.kernel, o);
  const TensorD gy = random_uniform({2, 4, out}, rng);
  const TensorD w = random_uniform({4, 3, c.kernel}, rng);
  const int64_t length = c.length;
  EXPECT_TRUE(gradients_are_correct(
      [o, length](const Inputs& in) { return conv1d_backward_input(in[0], in[1], length, o); }, {gy, w}));
}

TEST_P(Conv1dGradcheck, BackwardWeight) {
  const Conv1dCase c = GetParam();
  const Conv1dOptions o{c.stride, c.padding, c.dilation};
  std::mt19937_64 rng(23);
  const int64_t out = conv1d_output_length(c.length, c.kernel, o);
  const TensorD x = random_uniform({2, 3, c.length}, rng);
  const TensorD gy = random_uniform({2, 4, out}, rng);
  const int64_t kernel = c.kernel;
  EXPECT_TRUE(gradients_are_correct(
      [o, kernel](const Inputs& in) { return conv1d_backward_weight(in[0], in[1], kernel, o); }, {x, gy}));
}

// Output lengths 4, 8, 16 and 32 at strides 1 and 2 take the fixed-length
// im2col (the networks' convolutions); the lengths around them the general
// one. Both must match the direct loops, forward and in the weight gradient.
TEST(Conv1dTest, FixedLengthPatchesMatchDirectLoops) {
  for (const int64_t stride : {1, 2}) {
    for (const int64_t out_length : {3, 4, 5, 8, 16, 32}) {
      for (const Conv1dOptions o : {Conv1dOptions{stride, 2, 1}, Conv1dOptions{stride, 0, 1},
                                    Conv1dOptions{stride, 4, 2}, Conv1dOptions{stride, 1, 3}}) {
        const int64_t kernel = 5, reach = o.dilation * (kernel - 1);
        const int64_t length = (out_length - 1) * stride + reach + 1 - 2 * o.padding + (stride - 1);
        if (length < 1) continue;
        ASSERT_EQ(conv1d_output_length(length, kernel, o), out_length);
        std::mt19937_64 rng(static_cast<uint64_t>(stride * 1000 + out_length * 10 + o.padding));
        const TensorD x = random_uniform({3, 4, length}, rng);
        const TensorD w = random_uniform({2, 4, kernel}, rng);
        const TensorD y = conv1d(x, w, o);
        const std::vector<double> expected = direct_conv1d(x, w, o);
        ASSERT_EQ(static_cast<std::size_t>(y.numel()), expected.size());
        for (std::size_t i = 0; i < expected.size(); ++i) {
          ASSERT_NEAR(y.data()[i], expected[i], 1e-12)
              << "stride " << stride << " length " << out_length << " padding " << o.padding << " at " << i;
        }
      }
    }
  }
  std::mt19937_64 rng(41);
  const Conv1dOptions o{2, 2, 1};
  const TensorD x = random_uniform({2, 3, 16}, rng);  // output length 8, stride 2
  const TensorD gy = random_uniform({2, 4, 8}, rng);
  EXPECT_TRUE(
      gradients_are_correct([o](const Inputs& in) { return conv1d_backward_weight(in[0], in[1], 5, o); }, {x, gy}));
}

// gx[b, c, i] = sum over (o, k, t) with t*s + k*d - p = i of w[o, c, k] gy[b, o, t]: the input gradient by its
// definition.
std::vector<double> direct_input_gradient(const TensorD& gy, const TensorD& w, int64_t length, const Conv1dOptions& o) {
  const int64_t batch = gy.size(0), outs = gy.size(1), out_length = gy.size(2);
  const int64_t channels = w.size(1), kernel = w.size(2);
  std::vector<double> gx(static_cast<std::size_t>(batch * channels * length), 0.0);
  for_each_tap(batch, outs, out_length, channels, kernel, length, o,
               [&](int64_t b, int64_t f, int64_t t, int64_t c, int64_t k, int64_t i) {
                 gx[static_cast<std::size_t>((b * channels + c) * length + i)] +=
                     w.data()[(f * channels + c) * kernel + k] * gy.data()[(b * outs + f) * out_length + t];
               });
  return gx;
}

// Stride 1 with no more output than input channels computes the input
// gradient as a direct convolution of grad_y (flipped weights); it must match
// the definition, for output lengths on the fixed-length paths and off them,
// and differentiate like the others.
TEST(Conv1dTest, StrideOneInputGradientMatchesItsDefinition) {
  for (const int64_t length : {8, 9, 16}) {
    for (const Conv1dOptions o :
         {Conv1dOptions{1, 2, 1}, Conv1dOptions{1, 0, 1}, Conv1dOptions{1, 4, 2}, Conv1dOptions{1, 1, 1}}) {
      std::mt19937_64 rng(static_cast<uint64_t>(length * 10 + o.padding));
      const TensorD w = random_uniform({3, 4, 5}, rng);  // 3 outputs <= 4 inputs
      const int64_t out = conv1d_output_length(length, 5, o);
      if (out < 1) continue;
      const TensorD gy = random_uniform({2, 3, out}, rng);
      const TensorD gx = conv1d_backward_input(gy, w, length, o);
      const std::vector<double> expected = direct_input_gradient(gy, w, length, o);
      ASSERT_EQ(static_cast<std::size_t>(gx.numel()), expected.size());
      for (std::size_t i = 0; i < expected.size(); ++i) {
        ASSERT_NEAR(gx.data()[i], expected[i], 1e-12) << "length " << length << " padding " << o.padding << " at " << i;
      }
    }
  }
  std::mt19937_64 rng(52);
  const Conv1dOptions o{1, 2, 1};
  const TensorD x = random_uniform({2, 4, 8}, rng);
  const TensorD w = random_uniform({3, 4, 5}, rng);
  EXPECT_TRUE(gradients_are_correct([o](const Inputs& in) { return conv1d(in[0], in[1], o); }, {x, w}));
  const TensorD gy = random_uniform({2, 3, 8}, rng);
  EXPECT_TRUE(
      gradients_are_correct([o](const Inputs& in) { return conv1d_backward_input(in[0], in[1], 8, o); }, {gy, w}));
}

// The stride-2 input gradient (col2im) must match its definition on the
// fixed-length paths (output lengths 4, 8, 16, 32) and off them, for input
// lengths of both parities and several paddings and dilations, and
// differentiate like the others.
TEST(Conv1dTest, StrideTwoInputGradientMatchesItsDefinition) {
  for (const int64_t out_length : {3, 4, 8, 16, 32}) {
    for (const Conv1dOptions o : {Conv1dOptions{2, 2, 1}, Conv1dOptions{2, 0, 1}, Conv1dOptions{2, 4, 2},
                                  Conv1dOptions{2, 1, 3}, Conv1dOptions{2, 3, 1}}) {
      const int64_t reach = o.dilation * 4;
      for (const int64_t extra : {0, 1}) {  // input lengths whose padded rows differ in parity
        const int64_t length = (out_length - 1) * 2 + reach + 1 - 2 * o.padding + extra;
        if (length < 1 || conv1d_output_length(length, 5, o) != out_length) continue;
        std::mt19937_64 rng(static_cast<uint64_t>(out_length * 100 + o.padding * 10 + extra));
        const TensorD w = random_uniform({3, 4, 5}, rng);
        const TensorD gy = random_uniform({2, 3, out_length}, rng);
        const TensorD gx = conv1d_backward_input(gy, w, length, o);
        const std::vector<double> expected = direct_input_gradient(gy, w, length, o);
        ASSERT_EQ(static_cast<std::size_t>(gx.numel()), expected.size());
        for (std::size_t i = 0; i < expected.size(); ++i) {
          ASSERT_NEAR(gx.data()[i], expected[i], 1e-12)
              << "output length " << out_length << " padding " << o.padding << " dilation " << o.dilation
              << " input length " << length << " at " << i;
        }
      }
    }
  }
  std::mt19937_64 rng(53);
  const Conv1dOptions o{2, 2, 1};
  const TensorD w = random_uniform({3, 4, 5}, rng);
  const TensorD gy = random_uniform({2, 3, 8}, rng);
  EXPECT_TRUE(
      gradients_are_correct([o](const Inputs& in) { return conv1d_backward_input(in[0], in[1], 16, o); }, {gy, w}));
}

// With upsample f, each op equals the same op over upsample_nearest1d(x, f),
// value for value (the same sums in the same order), on the fixed-length
// paths (output lengths 8 and 16) and the general ones (6, 10); and all three
// pass the first- and second-order checks.
void expect_same_values(const TensorD& fused, const TensorD& reference, const std::string& what) {
  ASSERT_EQ(fused.shape(), reference.shape()) << what;
  for (int64_t i = 0; i < fused.numel(); ++i) ASSERT_EQ(fused.data()[i], reference.data()[i]) << what << " at " << i;
}

TEST(Conv1dTest, UpsampledInputEqualsTheConvolutionOfTheUpsampledCopy) {
  for (const int64_t factor : {2, 3}) {
    for (const int64_t length : {3, 4, 5, 8}) {
      for (const Conv1dOptions plain : {Conv1dOptions{1, 2, 1}, Conv1dOptions{2, 2, 1}, Conv1dOptions{1, 1, 2}}) {
        Conv1dOptions fused = plain;
        fused.upsample = factor;
        std::mt19937_64 rng(static_cast<uint64_t>(factor * 100 + length));
        const TensorD x = random_uniform({2, 3, length}, rng);
        const TensorD w = random_uniform({4, 3, 5}, rng);
        const TensorD narrow_w = random_uniform({2, 3, 5}, rng);  // fewer outputs: the stride-1 flipped path
        const TensorD up = upsample_nearest1d(x, factor);
        const int64_t out = conv1d_output_length(length, 5, fused);
        if (out < 1) continue;
        ASSERT_EQ(out, conv1d_output_length(length * factor, 5, plain));
        const TensorD gy = random_uniform({2, 4, out}, rng);
        const std::string what = "factor " + std::to_string(factor) + " length " + std::to_string(length) + " stride " +
                                 std::to_string(plain.stride);
        expect_same_values(conv1d(x, w, fused), conv1d(up, w, plain), "conv1d, " + what);
        const TensorD folded = conv1d_backward_input(gy, w, length * factor, plain);
        TensorD expected = TensorD::empty({2, 3, length});
        for (int64_t i = 0; i < expected.numel(); ++i) {
          double sum = folded.data()[i * factor];
          for (int64_t f = 1; f < factor; ++f) sum += folded.data()[i * factor + f];
          expected.data()[i] = sum;
        }
        expect_same_values(conv1d_backward_input(gy, w, length, fused), expected, "backward_input, " + what);
        const TensorD narrow_gy = random_uniform({2, 2, out}, rng);
        const TensorD narrow_folded = conv1d_backward_input(narrow_gy, narrow_w, length * factor, plain);
        for (int64_t i = 0; i < expected.numel(); ++i) {
          double sum = narrow_folded.data()[i * factor];
          for (int64_t f = 1; f < factor; ++f) sum += narrow_folded.data()[i * factor + f];
          expected.data()[i] = sum;
        }
        expect_same_values(conv1d_backward_input(narrow_gy, narrow_w, length, fused), expected,
                           "backward_input (fewer outputs), " + what);
        expect_same_values(conv1d_backward_weight(x, gy, 5, fused), conv1d_backward_weight(up, gy, 5, plain),
                           "backward_weight, " + what);
      }
    }
  }
}

TEST(Conv1dTest, UpsampledInputPassesGradcheck) {
  const Conv1dOptions o{1, 2, 1, 2};
  std::mt19937_64 rng(51);
  const TensorD x = random_uniform({2, 3, 4}, rng);  // output length 8: the fixed-length paths
  const TensorD w = random_uniform({2, 3, 5}, rng);
  const TensorD gy = random_uniform({2, 2, 8}, rng);
  EXPECT_TRUE(gradients_are_correct([o](const Inputs& in) { return conv1d(in[0], in[1], o); }, {x, w}));
  EXPECT_TRUE(
      gradients_are_correct([o](const Inputs& in) { return conv1d_backward_input(in[0], in[1], 4, o); }, {gy, w}));
  EXPECT_TRUE(
      gradients_are_correct([o](const Inputs& in) { return conv1d_backward_weight(in[0], in[1], 5, o); }, {x, gy}));
  const Conv1dOptions odd{2, 1, 1, 3};
  const TensorD x5 = random_uniform({1, 2, 5}, rng);  // output length 8 at stride 2 from 15 steps
  EXPECT_TRUE(gradients_are_correct([odd](const Inputs& in) { return conv1d(in[0], in[1], odd); },
                                    {x5, random_uniform({2, 2, 3}, rng)}));
}

INSTANTIATE_TEST_SUITE_P(StridePaddingDilation, Conv1dGradcheck,
                         ::testing::Values(Conv1dCase{1, 0, 1, 9, 3}, Conv1dCase{1, 1, 1, 8, 3},
                                           Conv1dCase{2, 1, 1, 9, 3}, Conv1dCase{1, 2, 2, 10, 3},
                                           Conv1dCase{2, 2, 2, 11, 3}, Conv1dCase{1, 0, 1, 6, 1}));

// Short outputs with long patches take im2row + gemm_nt_narrow in an AVX-512
// build (the generator's convolutions at batch 1); the rest im2col + gemm.
// The two must agree, and the narrow one must differentiate like the other.
TEST(Conv1dTest, NarrowPathAgreesWithTheWidePathAndPassesGradcheck) {
  for (const Conv1dOptions o : {Conv1dOptions{1, 2, 1}, Conv1dOptions{2, 1, 1}, Conv1dOptions{1, 4, 2}}) {
    std::mt19937_64 rng(31);
    const TensorD x = random_uniform({1, 64, 8}, rng);  // patch 64 x 5 = 320, <= 8 output columns: narrow
    const TensorD w = random_uniform({6, 64, 5}, rng);
    const TensorD narrow = conv1d(x, w, o);
    // The same input five times over: 5 x out_length columns, the wide path.
    std::vector<double> stacked;
    for (int copy = 0; copy < 5; ++copy) stacked.insert(stacked.end(), x.data(), x.data() + x.numel());
    const TensorD wide = conv1d(TensorD::from_vector({5, 64, 8}, stacked), w, o);
    ASSERT_EQ(narrow.shape(), (Shape{1, 6, conv1d_output_length(8, 5, o)}));
    for (int64_t copy = 0; copy < 5; ++copy) {
      for (int64_t i = 0; i < narrow.numel(); ++i) {
        ASSERT_NEAR(narrow.data()[i], wide.data()[copy * narrow.numel() + i], 1e-12) << "copy " << copy << " i " << i;
      }
    }
  }
  std::mt19937_64 rng(32);
  const TensorD x = random_uniform({1, 52, 6}, rng);  // patch 260
  const TensorD w = random_uniform({3, 52, 5}, rng);
  const Conv1dOptions o{1, 2, 1};
  EXPECT_TRUE(gradients_are_correct([o](const Inputs& in) { return conv1d(in[0], in[1], o); }, {x, w}));
}

}  // namespace
}  // namespace motion
