// dropout: inverted scaling, eval identity, determinism, and
// first/second-order checks with a fixed mask (the same seed per evaluation).
#include "core/ops/dropout.h"

#include <gtest/gtest.h>

#include <random>

#include "tests/support/gradcheck.h"

namespace motion {
namespace {

using test::gradients_are_correct;
using test::to_vector;
using Inputs = std::vector<TensorD>;

TEST(DropoutTest, EvalIsIdentityAndTrainingScalesSurvivors) {
  std::mt19937_64 rng(91);
  const TensorD x = TensorD::ones({1000});
  EXPECT_EQ(to_vector(dropout(x, 0.3, false, rng)), to_vector(x));
  const std::vector<double> y = to_vector(dropout(x, 0.3, true, rng));
  int zeros = 0;
  for (double v : y) {
    if (v == 0) {
      ++zeros;
    } else {
      EXPECT_NEAR(v, 1 / 0.7, 1e-15);
    }
  }
  EXPECT_GT(zeros, 230);
  EXPECT_LT(zeros, 370);
}

TEST(DropoutTest, SameSeedSameMask) {
  const TensorD x = TensorD::ones({64});
  std::mt19937_64 a(5), b(5);
  EXPECT_EQ(to_vector(dropout(x, 0.5, true, a)), to_vector(dropout(x, 0.5, true, b)));
}

TEST(DropoutTest, RejectsInvalidProbability) {
  std::mt19937_64 rng(1);
  EXPECT_THROW(dropout(TensorD::ones({2}), 1.0, true, rng), std::invalid_argument);
  EXPECT_THROW(dropout(TensorD::ones({2}), -0.1, true, rng), std::invalid_argument);
}

TEST(DropoutGradcheck, FixedMask) {
  std::mt19937_64 data(92);
  EXPECT_TRUE(gradients_are_correct(
      [](const Inputs& in) {
        std::mt19937_64 rng(7);  // the same mask at every evaluation
        return dropout(in[0], 0.4, true, rng);
      },
      {test::random_uniform({4, 6}, data)}));
}

}  // namespace
}  // namespace motion
